// libFuzzer target for the network message decoder (src/net/protocol.cpp): any datagram decodes
// to a message or to a refusal phrase, never a crash; a message that decodes encodes to bytes
// that decode again (decoding may normalise a rotation, so the bytes need not be the same).
#include "crumple/net/protocol.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace net = crumple::net;
  const net::Decoded decoded = net::decode({data, size});
  if (!decoded.ok()) {
    if (decoded.error.find('\n') != std::string::npos) {
      std::fprintf(stderr, "net_message_fuzzer: refusal of two lines: %s\n", decoded.error.c_str());
      std::abort();
    }
    return 0;
  }
  const std::vector<uint8_t> encoded = net::encode(std::get<net::Message>(decoded.message));
  const net::Decoded again = net::decode(encoded);
  if (!again.ok()) {
    std::fprintf(stderr, "net_message_fuzzer: a decoded message encodes to a packet it refuses: %s\n", again.error.c_str());
    std::abort();
  }
  return 0;
}
