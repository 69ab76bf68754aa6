#include "preview/gl_program.h"

#include <epoxy/gl.h>

#include "preview/gl_context.h"

namespace gt::preview {
namespace {

constexpr std::string_view kVersionLine = "#version 330 core\n";

std::string names(const std::vector<ShaderPiece>& pieces) {
  std::string out;
  for (const ShaderPiece& p : pieces) {
    if (!out.empty()) out += " + ";
    out += p.name;
  }
  return out;
}

GLuint compile(GLenum stage, const std::vector<ShaderPiece>& pieces) {
  std::string source(kVersionLine);
  for (const ShaderPiece& p : pieces) {
    // #line keeps the driver's line numbers relative to each piece (string number = piece).
    source += "#line 1 " + std::to_string(&p - pieces.data() + 1) + "\n";
    source += p.text;
    source += '\n';
  }
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_FALSE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw GlError(std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader (" +
                  names(pieces) + ") does not compile; in the log, 'N(line)' is piece N:\n" + log);
  }
  return shader;
}

}  // namespace

GlProgram::GlProgram(const std::vector<ShaderPiece>& vertex,
                     const std::vector<ShaderPiece>& fragment) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (ok == GL_FALSE) {
    GLint length = 0;
    glGetProgramiv(program_, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program_, length, nullptr, log.data());
    glDeleteProgram(program_);
    program_ = 0;
    throw GlError("shader program (" + names(vertex) + " | " + names(fragment) +
                  ") does not link:\n" + log);
  }
}

GlProgram::~GlProgram() {
  if (program_ != 0) glDeleteProgram(program_);
}

int GlProgram::uniform(const char* name) const {
  return glGetUniformLocation(program_, name);
}

}  // namespace gt::preview
