#pragma once
// Errors as values: public (include/lucent/result.hpp), shared with apps.
#include "lucent/result.hpp"
