#ifndef GLINT_INPUTS_DECLARED
TextureCube<float4> glintCube : register(t1);    // this frame's six faces: an _SRGB format, linear filtering
SamplerState glintCubeSampler : register(s1);
#endif
#define GLINT_CUBE_SAMPLE(d) glintCube.Sample(glintCubeSampler, d)
