# tests of the codec module
dnmpc_add_test(codec_test
  SOURCES
    chebyshev_series_test.cc
    codec_round_trip_test.cc
    decode_validation_test.cc
    decoded_trajectory_test.cc
    neural_network_encoder_test.cc
    tanh_network_test.cc
    tanh_projection_fit_test.cc
  LIBS dnmpc::codec)
# Its own binary: it replaces the global operator new to count allocations.
dnmpc_add_test(codec_allocation_test SOURCES codec_allocation_test.cc LIBS dnmpc::codec)
