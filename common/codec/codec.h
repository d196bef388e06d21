// The trajectory codecs in one include: encoders (trajectory_encoder.h and one header per
// codec), the receiver's decoder (decoded_trajectory.h), sizes (codec_size.h) and the wire
// layout of each codec (codec_layout.h).
#pragma once

#include "common/codec/chebyshev_encoder.h"
#include "common/codec/codec_layout.h"
#include "common/codec/codec_size.h"
#include "common/codec/decoded_trajectory.h"
#include "common/codec/encoded_trajectory.h"
#include "common/codec/neural_network_encoder.h"
#include "common/codec/raw_encoder.h"
#include "common/codec/trajectory_encoder.h"
