// libFuzzer target: the .drc loader (libdraco's decoder and lucent's checks
// of what it decodes). A crash, sanitizer report, leak, timeout or broken
// promise (fuzz_check.hpp) is a finding; a refused input is an error value.
#include <cstddef>
#include <cstdint>

#include "assets/draco_file.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto mesh = lucent::assets::decodeDraco(data, size, "fuzz.drc");
  lucent::fuzz::report("fuzz_drc", mesh ? nullptr : &mesh.error().message);
  if (mesh) {
    lucent::fuzz::keep(lucent::fuzz::checkMesh(mesh.value()));
  } else if (mesh.error().message.empty()) {
    lucent::fuzz::broken("an error without a message");
  }
  return 0;
}
