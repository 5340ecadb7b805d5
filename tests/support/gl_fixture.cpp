#include "support/gl_fixture.hpp"

#include <string>

namespace lucent::test {

std::unique_ptr<Display> GlTest::display_;
std::unique_ptr<GlErrorTrap> GlTest::trap_;

void GlTest::SetUpTestSuite() {
  if (display_) return;
  auto d = Display::create();
  ASSERT_TRUE(d.ok()) << d.error().message;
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
