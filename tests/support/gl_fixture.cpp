#include "support/gl_fixture.hpp"

#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>

namespace lucent::test {

std::unique_ptr<Display> GlTest::display_;
std::unique_ptr<GlErrorTrap> GlTest::trap_;

// Mesa dlcloses its driver at exit, after which LeakSanitizer cannot name the
// frames of the driver's own lifetime allocations, and the suppressions in
// support/test_environment.cpp could not match them. Pinning every loaded
// object keeps them symbolizable.
void pinLoadedLibraries() {
  std::vector<std::string> paths;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        if (info->dlpi_name && info->dlpi_name[0])
          static_cast<std::vector<std::string>*>(out)->push_back(info->dlpi_name);
        return 0;
      },
      &paths);
  for (const auto& p : paths) dlopen(p.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

void GlTest::SetUpTestSuite() {
  if (display_) return;
  auto d = Display::create();
  ASSERT_TRUE(d.ok()) << d.error().message;
  pinLoadedLibraries();
  display_ = std::move(d.value());
  trap_ = std::make_unique<GlErrorTrap>(*display_);
}

void GlTest::TearDownTestSuite() {
  trap_.reset();
  display_.reset();
}

void GlTest::SetUp() {
  ASSERT_NE(display_, nullptr) << "no GL display";
  ASSERT_TRUE(display_->makeCurrent().ok());
  trap_->drain();
}

void GlTest::TearDown() {
  if (!trap_) return;
  for (const std::string& e : trap_->drain()) ADD_FAILURE() << "GL error: " << e;
}

}  // namespace lucent::test
