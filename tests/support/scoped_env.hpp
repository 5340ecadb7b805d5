#pragma once
// Sets an environment variable for a scope and puts back what was there, so
// a test's own switch does not drop one the whole run was started with
// (tools/test.sh reruns the GL suite under LUCENT_GLES2_MINIMUMS).
#include <cstdlib>
#include <optional>
#include <string>

namespace lucent::test {

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace lucent::test
