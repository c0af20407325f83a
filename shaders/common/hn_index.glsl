// Flat invocation index for 1-D work folded into x and y (see Stream::groups_for).
// A macro, not a function: gl_WorkGroupSize must be read after the shader's local_size
// layout, and an #include usually comes before it (glslang folds the default 1x1x1 otherwise).
#ifndef HN_INDEX_GLSL
#define HN_INDEX_GLSL
#define hn_global_index() \
  ((gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x)
#endif
