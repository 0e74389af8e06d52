// GLSL-only: reading a reprojected history (docs/temporal.md), shared by TemporalPass's
// resolves (shaders/temporal.comp) and the AO resolve fused into SsaoPass (shaders/ssao.comp's
// SSAO_TEMPORAL variant). Before including it, the includer declares the camera
// (lib/camera.glsl), the constant kVelocityTarget, the textures `velocity` (xy UV motion, z
// previous view distance), `history`, `historyDepth` (the previous frame's depth) and
// `historyNormal` (its gbuffer1), with TEMPORAL_SSR also `historyAge`, and defines Value
// (float: AO; vec4: reflection colour and weight).
// With TEMPORAL_AO_TILES the includer also declares the resolved image `resolved` (RG16F: AO,
// age), the blur's output `aoFinal` (R16F), the blur's tile list (`tileCount`, `tiles[]`), its
// indirect arguments (`tileGroups[3]`), one flag per 8x8 tile (`tileFlags[]`, all cleared
// before the pass) and the constant kShrinkAge, for storeAoTiles and storeSkyTiles.
#ifndef GLOAM_LIB_TEMPORAL_HISTORY_GLSL
#define GLOAM_LIB_TEMPORAL_HISTORY_GLSL

bool finite4(vec4 v) {
  return !any(isnan(v)) && !any(isinf(v));
}

// Where the surface at pixel p (depth d > 0, world position P) was in the previous frame: its
// UV and its view distance there, from the velocity target (right for moving draws) or from
// the previous camera (static geometry).
void previousPosition(ivec2 p, vec3 P, out vec2 prevUv, out float prevDepth) {
  if (kVelocityTarget) {
    vec4 v = texelFetch(velocity, p, 0);
    prevUv = (vec2(p) + 0.5) * camera.viewport.zw - v.xy;
    prevDepth = v.z;
  } else {
    vec4 prevClip = camera.prevViewProj * vec4(P, 1.0);
    prevUv = prevClip.xy / prevClip.w * 0.5 + 0.5;
    prevDepth = -(camera.prevView * vec4(P, 1.0)).z;
  }
}

// The history at prevUv, read with bilinear weights over its 4 nearest texels, of which a texel
// counts only when the surface stored there is this one: its view distance (the previous
// depth linearized with the previous camera) within depthTolerance x prevDepth of prevDepth,
// its normal within normalTolerance (cosine) of N. Texels outside the image, a reset
// (camera.frame.y == 0) and non-finite values count as rejected. Returns the accepted weight
// (0: no history) and, where it is positive, the weighted means of the accepted texels' values
// (SSR: colour premultiplied by weight) and ages.
float readHistory(ivec2 size, vec2 prevUv, float prevDepth, vec3 N, float depthTolerance,
                  float normalTolerance, out Value hist, out float histAge) {
  hist = Value(0.0);
  histAge = 0.0;
  float weight = 0.0;
  bool usable = camera.frame.y != 0u && prevDepth > 0.0 && !isnan(prevUv.x) &&
                !isnan(prevUv.y) && !isinf(prevUv.x) && !isinf(prevUv.y) &&
                all(greaterThanEqual(prevUv, vec2(0.0))) && all(lessThanEqual(prevUv, vec2(1.0)));
  if (!usable) return 0.0;
  vec2 t = prevUv * vec2(size) - 0.5;
  ivec2 base = ivec2(floor(t));
  vec2 f = t - vec2(base);
  float tolerance = depthTolerance * prevDepth;
  for (int k = 0; k < 4; ++k) {
    ivec2 o = ivec2(k & 1, k >> 1);
    ivec2 q = base + o;
    // A texel outside the image weighs nothing; it is read at the clamped texel (texelFetch
    // outside the image is undefined), as llvmpipe runs every tap's code anyway.
    bool inside = all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size));
    q = clamp(q, ivec2(0), size - 1);
    float bw = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
    float hd = texelFetch(historyDepth, q, 0).r;  // 0 where nothing was drawn
    float gd = prevViewDistance(hd);
    vec3 gn = octDecode(texelFetch(historyNormal, q, 0).rg);
    vec4 h = texelFetch(history, q, 0);
    bool same = inside && bw > 0.0 && hd > 0.0 &&
                abs(gd - prevDepth) <= tolerance &&  // also rejects NaN
                dot(gn, N) >= normalTolerance;
#ifdef TEMPORAL_SSR
    float a = texelFetch(historyAge, q, 0).r;
    // NaN or Inf never enter history.
    if (same && finite4(h) && a >= 0.0 && a <= 4096.0) {
      h.a = clamp(h.a, 0.0, 1.0);
      hist += bw * vec4(h.rgb * h.a, h.a);  // premultiplied, as the blend
      histAge += bw * a;
      weight += bw;
    }
#else
    // The history is what the resolve wrote: AO in [0, 1], an age in [1, maxHistory]. The
    // range tests also reject NaN and Inf.
    float a = h.g;
    if (same && h.r >= 0.0 && h.r <= 1.0 && a >= 0.0 && a <= 4096.0) {
      hist += bw * h.r;
      histAge += bw * a;
      weight += bw;
    }
#endif
  }
  if (weight > 1e-3) {
    hist /= weight;
    histAge /= weight;
  }
  return weight;
}

#ifndef TEMPORAL_SSR
// The accumulated AO of a pixel: the new frame's AO `cur` blended with its history (an
// exponential blend whose weight for the new frame is 1/age, age = the history's age + 1, at
// most maxHistory), or the new frame alone (age 1) where no history was accepted. Always
// within [0, 1].
float blendAo(float cur, float hist, float histAge, float weight, float maxHistory,
              out float age) {
  if (!(weight > 1e-3)) {  // disoccluded, off-screen, reset: the new frame alone
    age = 1.0;
    return cur;
  }
  age = min(histAge + 1.0, maxHistory);
  return clamp(mix(hist, cur, 1.0 / age), 0.0, 1.0);
}
#endif

#ifdef TEMPORAL_AO_TILES
// Lists pixel p's 8x8 tile for the blur (ssao_blur.comp's BLUR_TILES) once, without a
// work-group barrier: the first pixel of a tile to set its flag appends it. (A barrier makes
// llvmpipe run the pass as coroutines; the shared-memory flag it needed cost 10-20 % of the
// resolve, docs/temporal.md.)
void listYoungTile(ivec2 p, ivec2 size) {
  uint tilesX = (uint(size.x) + 7u) >> 3u;
  uvec2 tile = uvec2(p) >> 3u;
  if (atomicOr(tileFlags[tile.y * tilesX + tile.x], 1u) == 0u) {
    uint slot = atomicAdd(tileCount, 1u);
    tiles[slot] = tile.x | (tile.y << 16u);
    // One blur group per listed tile, capped: the blur strides through the list by the
    // groups dispatched, so any count fits the device's work-group limits.
    atomicMax(tileGroups[0], min(slot + 1u, GLOAM_LIST_MAX_GROUPS));
  }
}

// A covered pixel's accumulated AO `v` of age `age`: the resolved image, and the blur's result
// where its footprint is none (the pixel's own AO), else the pixel's tile is listed for the
// blur. The test is on the age as the RG16F image holds it, which the blur reads.
void storeAoTiles(ivec2 p, float v, float age, ivec2 size) {
  imageStore(resolved, p, vec4(v, age, 0.0, 0.0));
  imageStore(aoFinal, p, vec4(v));
  if (unpackHalf2x16(packHalf2x16(vec2(age, 0.0))).x < float(kShrinkAge)) listYoungTile(p, size);
}

// The sky: AO `cur` at age 1 (nothing accumulates), and 1 as the blur's output, as it writes it.
void storeSkyTiles(ivec2 p, float cur) {
  imageStore(resolved, p, vec4(cur, 1.0, 0.0, 0.0));
  imageStore(aoFinal, p, vec4(1.0));
}
#endif

#endif
