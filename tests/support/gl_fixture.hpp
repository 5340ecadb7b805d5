#pragma once
// One surfaceless display per test binary; every GL test ends by asserting
// that no GL error happened (KHR_debug where present, else glGetError).
#include <memory>

#include <gtest/gtest.h>

#include "platform/display.hpp"
#include "platform/gl_debug.hpp"

namespace lucent::test {

// Keeps every loaded library (Mesa's driver) mapped past exit, so the leak
// checker's frames in it stay symbolized and its suppressions match: call it
// after creating a Display outside GlTest.
void pinLoadedLibraries();

class GlTest : public ::testing::Test {
 public:
  static void SetUpTestSuite();
  static void TearDownTestSuite();

 protected:
  void SetUp() override;
  void TearDown() override;
  static Display& display() { return *display_; }

  static std::unique_ptr<Display> display_;
  static std::unique_ptr<GlErrorTrap> trap_;
};

}  // namespace lucent::test
