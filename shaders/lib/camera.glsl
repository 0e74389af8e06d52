// GLSL-only: what differs between a perspective and an orthographic camera (Camera::orthographic,
// GpuCamera::depthParams.z), for shaders that declared the camera block as `camera`. Positions
// come from invViewProj in both cases; what needs care is the view distance of a depth or clip
// position and the direction to the viewer, which is one direction for all pixels when the view
// rays are parallel.
#ifndef GLOAM_LIB_CAMERA_GLSL
#define GLOAM_LIB_CAMERA_GLSL
#include "shared/depth.h"

bool cameraOrtho() {
  return camera.depthParams.z > 0.5;
}

// View distance t = -z_view of a reversed-Z depth.
float viewDistance(float d) {
  return linearizeDepth(d, camera.depthParams.x, camera.depthParams.y, camera.depthParams.z);
}

// View distance t of a reversed-Z depth the previous frame's camera wrote (its history).
float prevViewDistance(float d) {
  return linearizeDepth(d, camera.prevDepthParams.x, camera.prevDepthParams.y,
                        camera.prevDepthParams.z);
}

// View distance of a clip-space position (perspective: clip.w = t; orthographic: clip.w = 1
// and clip.z is the depth itself).
float clipViewDistance(vec4 clip) {
  return cameraOrtho() ? linearizeOrthoZ(clip.z, camera.depthParams.x, camera.depthParams.y)
                       : clip.w;
}

// Unit vector from world position p towards the viewer.
vec3 toViewer(vec3 p) {
  // The view matrix's third row is the camera's +Z axis in world space (it looks down -Z).
  return cameraOrtho()
             ? normalize(vec3(camera.view[0][2], camera.view[1][2], camera.view[2][2]))
             : normalize(camera.position.xyz - p);
}
#endif
