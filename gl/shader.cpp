#include "gl/shader.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

#include "gl/shader_sources.hpp"
#include "platform/gl_label.hpp"

namespace lucent::render {

const char* findShaderSource(std::string_view name) {
  for (const auto& s : embeddedShaders())
    if (name == s.name) return s.source;
  return nullptr;
}

std::string withIncludes(const std::string& source, int depth) {
  // GLSL ES 1.00 has no #include: a line `#include "name"` is replaced by the
  // embedded file of that name, itself with its includes (spot.inc includes
  // precision.inc), to a depth of 4 past which the line is left for the
  // compiler to refuse.
  std::string out;
  size_t pos = 0;
  while (pos < source.size()) {
    size_t eol = source.find('\n', pos);
    if (eol == std::string::npos) eol = source.size();
    const std::string line = source.substr(pos, eol - pos);
    const size_t q1 = line.find('"'), q2 = line.rfind('"');
    const char* inc = nullptr;
    if (depth < 4 && line.rfind("#include ", 0) == 0 && q1 != std::string::npos && q2 > q1)
      inc = findShaderSource(line.substr(q1 + 1, q2 - q1 - 1));
    out += inc ? withIncludes(inc, depth + 1) : line;
    out += '\n';
    pos = eol + 1;
  }
  return out;
}

std::string withDefines(const std::string& source, const std::string& defines) {
  const size_t eol = source.find('\n');
  if (source.rfind("#version", 0) != 0 || eol == std::string::npos) return defines + source;
  return source.substr(0, eol + 1) + defines + source.substr(eol + 1);
}

namespace {

std::string variantName(const ProgramDesc& d) {
  std::string v;
  for (char c : d.defines) v += c == '\n' ? ';' : c;
  return v.empty() ? "(no defines)" : v;
}

std::string infoLog(GLuint object, bool program) {
  GLint len = 0;
  program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &len)
          : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(static_cast<size_t>(len > 0 ? len : 1), '\0');
  program ? glGetProgramInfoLog(object, len, nullptr, log.data())
          : glGetShaderInfoLog(object, len, nullptr, log.data());
  std::string s(log.data());
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string stageText(const char* file, const ProgramDesc& desc) {
  const char* src = findShaderSource(file);
  return src ? withIncludes(withDefines(src, desc.defines)) : std::string();
}

bool wordIn(const std::string& text, const std::string& word) {
  const auto isWord = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool left = at == 0 || !isWord(text[at - 1]);
    const bool right = at + word.size() >= text.size() || !isWord(text[at + word.size()]);
    if (left && right) return true;
  }
  return false;
}

Result<ShaderObject> compile(GLenum type, const char* file, const ProgramDesc& desc) {
  const char* src = findShaderSource(file);
  if (!src) return platformError(std::string("shader ") + file + " is not embedded");
  const std::string text = stageText(file, desc);
  ShaderObject shader(glCreateShader(type));
  const char* p = text.c_str();
  glShaderSource(shader.id(), 1, &p, nullptr);
  glCompileShader(shader.id());
  GLint ok = 0;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (!ok)
    return platformError(std::string("shader ") + file + " [" + variantName(desc) +
                         "] failed to compile: " + infoLog(shader.id(), false));
  return shader;
}

}  // namespace

int uniformRows(GLuint program, const std::string& stage_source) {
  GLint count = 0, longest = 0;
  glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
  glGetProgramiv(program, GL_ACTIVE_UNIFORM_MAX_LENGTH, &longest);
  std::vector<char> name(static_cast<size_t>(std::max(longest, 1)));
  int rows = 0;
  for (GLint i = 0; i < count; ++i) {
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(program, GLuint(i), GLsizei(name.size()), nullptr, &size, &type, name.data());
    std::string n(name.data());
    if (const size_t b = n.find('['); b != std::string::npos) n.resize(b);
    if (!wordIn(stage_source, n)) continue;
    int per = 1;
    switch (type) {
      case GL_SAMPLER_2D:
      case GL_SAMPLER_CUBE: per = 0; break;  // texture units, not uniform storage
      case GL_FLOAT_MAT2: per = 2; break;
      case GL_FLOAT_MAT3: per = 3; break;
      case GL_FLOAT_MAT4: per = 4; break;
      default: break;
    }
    rows += per * size;
  }
  return rows;
}

Result<ProgramObject> buildProgram(const ProgramDesc& desc) {
  auto vs = compile(GL_VERTEX_SHADER, desc.vertex, desc);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, desc.fragment, desc);
  if (!fs) return fs.error();
  ProgramObject program(glCreateProgram());
  glAttachShader(program.id(), vs->id());
  glAttachShader(program.id(), fs->id());
  glBindAttribLocation(program.id(), kAttribPosition, "a_position");
  glBindAttribLocation(program.id(), kAttribNormal, "a_normal");
  glBindAttribLocation(program.id(), kAttribUv, "a_uv");
  glBindAttribLocation(program.id(), kAttribAb, "a_ab");
  glLinkProgram(program.id());
  GLint ok = 0;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (!ok)
    return platformError(std::string("program ") + desc.vertex + " + " + desc.fragment + " [" +
                         variantName(desc) + "] failed to link: " + infoLog(program.id(), true));
  labelGlObject(GlObject::program, program.id(), std::string(desc.vertex) + " + " + desc.fragment + " [" + variantName(desc) + "]");
  const struct {
    const char* file;
    int limit;
    const char* stage;
  } stages[] = {{desc.vertex, desc.max_vertex_vectors, "vertex"}, {desc.fragment, desc.max_fragment_vectors, "fragment"}};
  for (const auto& st : stages) {
    if (st.limit <= 0) continue;
    const int rows = uniformRows(program.id(), stageText(st.file, desc));
    if (rows > st.limit)
      return platformError(std::string("program ") + desc.vertex + " + " + desc.fragment + " [" + variantName(desc) +
                           "] needs " + std::to_string(rows) + " " + st.stage + " uniform vectors; this device has " +
                           std::to_string(st.limit));
  }
  return program;
}

}  // namespace lucent::render
