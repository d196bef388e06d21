# Trajectory codecs: the paper's network, Chebyshev series, raw samples; decoder and sizes.
add_library(dnmpc_codec
  chebyshev_encoder.cc
  chebyshev_series.cc
  codec_size.cc
  decoded_trajectory.cc
  encode_support.cc
  neural_network_encoder.cc
  raw_encoder.cc
  tanh_network.cc
  tanh_projection_fit.cc
  trajectory_encoder.cc)
add_library(dnmpc::codec ALIAS dnmpc_codec)
target_include_directories(dnmpc_codec PUBLIC ${PROJECT_SOURCE_DIR})
# CodecSettings comes from common/settings/scenario_settings.h, the codecs' names from its
# setting_names.h (dnmpc::settings).
target_link_libraries(dnmpc_codec PUBLIC dnmpc::core dnmpc::settings Eigen3::Eigen PRIVATE dnmpc_warnings)
