// The project's own OpenGL function table. Every GL call in render/ and ui/ goes through it,
// filled from the active context's getProcAddress (GLFW, OSMesa or EGL), because libGL and
// libOSMesa export the same symbols and cannot both be called directly from one binary.
#pragma once
#include <GL/glcorearb.h>

// GL 1.1 entry points that glcorearb.h declares without function-pointer typedefs.
typedef void(APIENTRYP PFNGLPOLYGONOFFSETPROC)(GLfloat factor, GLfloat units);
typedef void(APIENTRYP PFNGLDRAWELEMENTSPROC)(GLenum mode, GLsizei count, GLenum type, const void* indices);
typedef void(APIENTRYP PFNGLDRAWARRAYSPROC)(GLenum mode, GLint first, GLsizei count);
typedef void(APIENTRYP PFNGLGENTEXTURESPROC)(GLsizei n, GLuint* textures);
typedef void(APIENTRYP PFNGLBINDTEXTUREPROC)(GLenum target, GLuint texture);
typedef void(APIENTRYP PFNGLDELETETEXTURESPROC)(GLsizei n, const GLuint* textures);

#include "core/util/result.h"

#define MAR_GL_FUNCTIONS(X)                                                                          \
    X(PFNGLCLEARPROC, Clear) X(PFNGLCLEARCOLORPROC, ClearColor) X(PFNGLCLEARDEPTHPROC, ClearDepth)   \
    X(PFNGLVIEWPORTPROC, Viewport) X(PFNGLSCISSORPROC, Scissor) X(PFNGLENABLEPROC, Enable)           \
    X(PFNGLDISABLEPROC, Disable) X(PFNGLISENABLEDPROC, IsEnabled) X(PFNGLBLENDFUNCPROC, BlendFunc)   \
    X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate) X(PFNGLBLENDEQUATIONPROC, BlendEquation)        \
    X(PFNGLDEPTHFUNCPROC, DepthFunc) X(PFNGLDEPTHMASKPROC, DepthMask) X(PFNGLCULLFACEPROC, CullFace) \
    X(PFNGLCOLORMASKPROC, ColorMask) X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                        \
    X(PFNGLSTENCILFUNCPROC, StencilFunc) X(PFNGLSTENCILOPPROC, StencilOp)                            \
    X(PFNGLSTENCILMASKPROC, StencilMask) X(PFNGLCLEARSTENCILPROC, ClearStencil)                      \
    X(PFNGLGETERRORPROC, GetError) X(PFNGLGETSTRINGPROC, GetString) X(PFNGLGETINTEGERVPROC, GetIntegerv) \
    X(PFNGLREADPIXELSPROC, ReadPixels) X(PFNGLPIXELSTOREIPROC, PixelStorei) X(PFNGLFINISHPROC, Finish) \
    X(PFNGLREADBUFFERPROC, ReadBuffer) X(PFNGLDRAWBUFFERPROC, DrawBuffer) X(PFNGLLINEWIDTHPROC, LineWidth) \
    X(PFNGLCREATESHADERPROC, CreateShader) X(PFNGLSHADERSOURCEPROC, ShaderSource)                    \
    X(PFNGLCOMPILESHADERPROC, CompileShader) X(PFNGLGETSHADERIVPROC, GetShaderiv)                    \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) X(PFNGLDELETESHADERPROC, DeleteShader)            \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram) X(PFNGLATTACHSHADERPROC, AttachShader)                  \
    X(PFNGLDETACHSHADERPROC, DetachShader) X(PFNGLLINKPROGRAMPROC, LinkProgram)                      \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv) X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)          \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram) X(PFNGLUSEPROGRAMPROC, UseProgram)                      \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation) X(PFNGLGETATTRIBLOCATIONPROC, GetAttribLocation) \
    X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation) X(PFNGLUNIFORM1IPROC, Uniform1i)              \
    X(PFNGLUNIFORM1FPROC, Uniform1f) X(PFNGLUNIFORM1FVPROC, Uniform1fv) X(PFNGLUNIFORM2FPROC, Uniform2f) X(PFNGLUNIFORM3FVPROC, Uniform3fv) \
    X(PFNGLUNIFORM4FVPROC, Uniform4fv) X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)        \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) X(PFNGLGENBUFFERSPROC, GenBuffers)            \
    X(PFNGLBINDBUFFERPROC, BindBuffer) X(PFNGLBUFFERDATAPROC, BufferData)                            \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData) X(PFNGLGETBUFFERSUBDATAPROC, GetBufferSubData)          \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers) X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)    \
    X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)                                           \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                     \
    X(PFNGLDISABLEVERTEXATTRIBARRAYPROC, DisableVertexAttribArray)                                   \
    X(PFNGLDRAWELEMENTSPROC, DrawElements) X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex) \
    X(PFNGLDRAWARRAYSPROC, DrawArrays) X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                  \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer) X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)  \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                                     \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                                           \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                       \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)    \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                             \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                                             \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample)                       \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer) X(PFNGLGENTEXTURESPROC, GenTextures)                \
    X(PFNGLBINDTEXTUREPROC, BindTexture) X(PFNGLDELETETEXTURESPROC, DeleteTextures)                  \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D) X(PFNGLTEXPARAMETERIPROC, TexParameteri)                      \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture) X(PFNGLBINDSAMPLERPROC, BindSampler)                    \
    X(PFNGLTRANSFORMFEEDBACKVARYINGSPROC, TransformFeedbackVaryings)                                 \
    X(PFNGLBEGINTRANSFORMFEEDBACKPROC, BeginTransformFeedback)                                       \
    X(PFNGLENDTRANSFORMFEEDBACKPROC, EndTransformFeedback) X(PFNGLBINDBUFFERBASEPROC, BindBufferBase) \
    X(PFNGLPOLYGONMODEPROC, PolygonMode)

namespace mar::gl {

#define MAR_GL_DECLARE(type, name) extern type name;
MAR_GL_FUNCTIONS(MAR_GL_DECLARE)
#undef MAR_GL_DECLARE

using ProcLoader = void* (*)(const char* name);
// Fills the table from `loader` (names with the "gl" prefix). Fails naming the missing functions.
Status load(ProcLoader loader);
// The loader the table was last filled from (contexts reload it when they become current).
ProcLoader currentLoader();

}  // namespace mar::gl
