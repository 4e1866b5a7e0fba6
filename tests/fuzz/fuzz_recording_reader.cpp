// libFuzzer target: the recording reader and the standard message deserializers on arbitrary bytes.
// Damage must end reading quietly (RecordingReader::problem) or be refused with RecordingError or
// SerializationError. Every payload of a type's current version that its deserializer accepts must
// serialize back to the same bytes: the formats have one encoding per value, so anything else is a
// reader bug. (An older version's payload is written back in the current version's layout.)
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "percept/recording.hpp"
#include "percept/serialization.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (bool with_payload : {true, false}) {
    try {
      percept::RecordingReader reader(std::make_unique<std::istringstream>(bytes), "fuzz input");
      percept::RecordedPacket packet;
      while (reader.next(packet, with_payload)) {
        if (!with_payload) continue;
        try {
          const percept::Packet decoded = packet.decode();
          const percept::Serializer* current = percept::find_serializer(packet.stream->type);
          if (current != nullptr && current->version == packet.stream->type_version && percept::serialize(decoded) != packet.payload()) {
            std::fprintf(stderr, "a %s payload of %zu bytes does not serialize back to itself\n", packet.stream->type.c_str(),
                         packet.payload_size);
            std::abort();
          }
        } catch (const percept::SerializationError&) {
        }
      }
      (void)reader.problem();
    } catch (const percept::RecordingError&) {
    }
  }
  return 0;
}
