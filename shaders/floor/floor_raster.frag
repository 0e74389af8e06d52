#version 460
// Floor kernel of the G-buffer raster pass, its pixel half: every fragment the depth test
// keeps writes constants to the G-buffer's colour attachments and the HDR target (the real
// pass's formats), with no material, texture or normal work.
layout(location = 0) out vec4 outGBuffer0;
layout(location = 1) out vec2 outGBuffer1;
layout(location = 2) out vec4 outGBuffer2;
layout(location = 3) out vec4 outHdr;

void main() {
  outGBuffer0 = vec4(0.5, 0.5, 0.5, 1.0);
  outGBuffer1 = vec2(0.0, 1.0);
  outGBuffer2 = vec4(0.5, 0.0, 0.0, 0.0);
  outHdr = vec4(0.0);
}
