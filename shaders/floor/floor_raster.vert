#version 460
// Floor kernel of the G-buffer raster pass, its geometry half (floor_raster.frag the other):
// the frame's opaque and alpha-tested draws, the same triangles and indices, transformed by
// one matrix per draw from a position-only vertex (16 B against the scene's 64 B vertex):
// no normal, tangent, UVs, colour or previous position for the fragment stage.
layout(location = 0) in vec4 inPosition;
layout(push_constant, std430) uniform Push { mat4 clipFromObject; };

void main() { gl_Position = clipFromObject * vec4(inPosition.xyz, 1.0); }
