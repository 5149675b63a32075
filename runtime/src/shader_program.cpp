#include "shader_program.h"

#include "city/error.h"
#include "city/gl_program.h"
#include "embedded_shaders.h"

#include <epoxy/gl.h>

namespace city {

namespace {

std::string trimmed(std::string log)
{
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ' || log.back() == '\0')) {
        log.pop_back();
    }
    return log;
}

const EmbeddedShader& embeddedShader(const std::string& file)
{
    const EmbeddedShader* embedded = findEmbeddedShader(file);
    if (embedded == nullptr) {
        throw Error(ExitCode::Runtime, "shader '" + file + "' is not embedded in this build");
    }
    return *embedded;
}

} // namespace

unsigned linkProgram(const std::vector<ShaderSource>& stages)
{
    const GLuint program = glCreateProgram();
    std::vector<GLuint> shaders;
    auto cleanUp = [&] {
        for (GLuint shader : shaders) {
            glDeleteShader(shader);
        }
    };
    std::string names;
    for (const ShaderSource& stage : stages) {
        const char* text = stage.text.c_str();
        const GLuint shader = glCreateShader(stage.type);
        shaders.push_back(shader);
        glShaderSource(shader, 1, &text, nullptr);
        glCompileShader(shader);
        GLint ok = 0;
        glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
        if (ok == GL_FALSE) {
            GLint length = 0;
            glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
            std::string log(size_t(std::max(length, 1)), '\0');
            glGetShaderInfoLog(shader, length, nullptr, log.data());
            cleanUp();
            glDeleteProgram(program);
            throw Error(ExitCode::Runtime, "shader " + stage.name + " failed to compile: " + trimmed(log));
        }
        glAttachShader(program, shader);
        names += (names.empty() ? "" : ", ") + stage.name;
    }
    glLinkProgram(program);
    cleanUp();
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok == GL_FALSE) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program, length, nullptr, log.data());
        glDeleteProgram(program);
        throw Error(ExitCode::Runtime, "shader program (" + names + ") failed to link: " + trimmed(log));
    }
    return program;
}

unsigned buildProgram(const std::vector<ShaderStage>& stages, const std::string& defines)
{
    std::vector<ShaderSource> sources;
    for (const ShaderStage& stage : stages) {
        std::string text = "#version 450 core\n" + defines;
        for (const std::string& file : stage.prefix) {
            text += embeddedShader(file).source;
            text += "\n";
        }
        text += embeddedShader(stage.file).source;
        sources.push_back({stage.type, stage.file, std::move(text)});
    }
    return linkProgram(sources);
}

} // namespace city
