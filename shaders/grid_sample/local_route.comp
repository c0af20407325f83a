#version 450
#extension GL_GOOGLE_include_directive : require
// The local path's second pre-pass: per input tile of TILE x TILE pixels, the displacement
// range of the samples in the 3 x 3 output tiles around it (local_boxes.comp's runs of 8
// columns, two a tile). When
// every sample moves by less than TILE - 1 pixels, those are the only samples that can reach
// the tile, and the tile's gradient gathers from a window of that range. A displacement that
// large, or a range wider than MAX_SPREAD, sets `far` (integer OR: the same value in any
// order), and the sorted gather (bucket_fill, scan, bucket_sort, gather_input) runs instead.
// -DMIXED_BIT also sets bit 1 where a window is not one displacement (several, or none: the
// runs gather_local.comp lists), so the host, which reads the flag anyway, skips
// gather_local_rest.comp where no run is listed (its groups cost even when they return at once).
// Groups: (tile columns / 64, tile rows, N).
layout(local_size_x = 64) in;
#define TILE 16
#define MAX_SPREAD 4
layout(std430, binding = 0) readonly buffer Boxes { ivec4 box[]; };
layout(std430, binding = 1) writeonly buffer Window { ivec4 window[]; };
layout(std430, binding = 2) buffer Far { uint far_flag; };
layout(push_constant) uniform Push { uint runs; uint tiles_x; uint tiles_y; } pc;  // runs: W / 8
void main() {
  int tx = int(gl_GlobalInvocationID.x), ty = int(gl_WorkGroupID.y), n = int(gl_WorkGroupID.z);
  if (tx >= int(pc.tiles_x)) return;
  ivec4 own = ivec4(1 << 30, -(1 << 30), 1 << 30, -(1 << 30)), r = own;
  for (int sy = max(ty - 1, 0); sy <= min(ty + 1, int(pc.tiles_y) - 1); ++sy) {
    int x1 = min((tx + 2) * (TILE / 8), int(pc.runs));
    for (int x = max((tx - 1) * (TILE / 8), 0); x < x1; ++x) {
      ivec4 b = box[(n * int(pc.tiles_y) + sy) * int(pc.runs) + x];
      r = ivec4(min(r.x, b.x), max(r.y, b.y), min(r.z, b.z), max(r.w, b.w));
      if (sy == ty && x >= tx * (TILE / 8) && x < (tx + 1) * (TILE / 8)) own = ivec4(min(own.xz, b.xz), max(own.yw, b.yw)).xzyw;
    }
  }
  // corners x0, x0 + 1 within TILE - 1 of the sample: it reaches only the tiles next to its own
  bool far = own.x < -(TILE - 1) || own.y > TILE - 2 || own.z < -(TILE - 1) || own.w > TILE - 2;
  bool wide = r.x <= r.y && (r.y - r.x > MAX_SPREAD || r.w - r.z > MAX_SPREAD);
  if (far || wide) atomicOr(far_flag, 1u);
#ifdef MIXED_BIT
  if (!(r.x == r.y && r.z == r.w)) atomicOr(far_flag, 2u);
#endif
  window[(n * int(pc.tiles_y) + ty) * int(pc.tiles_x) + tx] = r;
}
