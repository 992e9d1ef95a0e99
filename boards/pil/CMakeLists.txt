# The processor-in-the-loop link (framing, CRC, sequence numbers), shared by the
# nodes' PIL firmware and the host simulation that drives them.
ugv_component(ugv_pil_link PORTABLE
  SOURCES link.cpp
  TESTS tests/pil/link_test.cpp tests/pil/master_params_test.cpp)
