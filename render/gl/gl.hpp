#pragma once
/// OpenGL core entry points as exported by libOSMesa: <GL/gl.h> with GL_GLEXT_PROTOTYPES, no
/// loader. Never link libGL (with it linked, every GL call silently does nothing).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
