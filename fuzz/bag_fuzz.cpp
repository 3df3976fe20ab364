// libFuzzer target for the bag readers: the first byte picks the parser, the rest is its input.
//   sel % 4 == 0: the ROS 1 bag parser on a memory source (topics, then the default topic, or
//                 /mag when bit 2 is set);
//   sel % 4 == 1: the CDR decoder, type (sel >> 2) % 4;  2: the ROS 1 message decoder, same types;
//   sel % 4 == 3: the ROS 1 parser with every topic it lists.
// Only the documented exceptions (IoError for content, InvalidArgument for the topic) may escape,
// and every column of a result has one value per stamp.
#include <cstddef>
#include <cstdint>
#include <span>

#include "latent/core/error.hpp"
#include "latent/io/bag.hpp"

namespace {

void check(const latent::io::BagRead& r) {
  for (const auto& c : r.table.columns)
    if (c.values.size() != r.table.time.values.size()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace latent::io;
  if (size == 0) return 0;
  const std::uint8_t sel = data[0];
  const std::span<const std::uint8_t> body(data + 1, size - 1);
  const BagMessageType types[] = {BagMessageType::imu, BagMessageType::magnetic_field,
                                  BagMessageType::vector3_stamped, BagMessageType::float64};
  try {
    switch (sel % 4) {
      case 0: {
        const MemorySource src(body, "fuzz.bag");
        (void)list_ros1_topics(src);
        check(read_ros1_bag(src, {(sel & 4) ? "/mag" : ""}));
        break;
      }
      case 1:
      case 2: {
        double row[6];
        const auto t = types[(sel >> 2) % 4];
        if (sel % 4 == 1)
          (void)decode_cdr_message(t, body, row, "fuzz");
        else
          (void)decode_ros1_message(t, body, row, "fuzz");
        break;
      }
      default: {
        const MemorySource src(body, "fuzz.bag");
        for (const auto& t : list_ros1_topics(src)) {
          try {
            check(read_ros1_bag(src, {t.name}));
          } catch (const latent::InvalidArgument&) {
          }
        }
        break;
      }
    }
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
