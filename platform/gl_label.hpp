#pragma once
// Names for tools (apitrace, RenderDoc): a label on every texture, buffer,
// program and framebuffer lucent makes, and a debug group around every pass
// (docs/architecture.md, "Debug names"). Through KHR_debug where it exists,
// else EXT_debug_label and EXT_debug_marker; where none does, every call
// here does nothing, and no GL call is made.
#include <string>

#include "platform/gl.hpp"

namespace lucent {

struct GlExt;

enum class GlObject { texture, buffer, program, framebuffer, renderbuffer };

// The entry points labels and groups go through, from the context's loaded
// extensions (null ones: that part off). Process-wide: lucent draws on one
// thread, and the pointers a driver gives stay valid.
void setGlLabels(const GlExt& ext);
bool glLabelsOn();
bool glGroupsOn();

// Labels an object, which must exist (bound once, as KHR_debug requires).
void labelGlObject(GlObject kind, GLuint id, const std::string& name);

// A debug group from construction to destruction.
class GlGroup {
 public:
  explicit GlGroup(const std::string& name);
  ~GlGroup();
  GlGroup(const GlGroup&) = delete;
  GlGroup& operator=(const GlGroup&) = delete;

 private:
  bool pushed_ = false;
};

}  // namespace lucent
