#pragma once
// The LUCENT_* variables that change what lucent does at run time (the
// switches of docs/command-line.md, "Environment switches"), checked: a
// value lucent cannot use would otherwise do nothing, or something else,
// without a word.
#include <string>
#include <vector>

namespace lucent {

// A switch (LUCENT_GLES2_MINIMUMS, LUCENT_FORCE_PBUFFER,
// LUCENT_DISABLE_FRAGMENT_HIGHP): on when set to anything but "" or "0".
bool switchOn(const char* name);

// One line for each such variable set to a value it does not take
// ("LUCENT_INJECT_OOM: 'foo' is not ..."); none where all are fine or unset.
std::vector<std::string> environmentWarnings();

}  // namespace lucent
