#ifndef GLINT_INPUTS_DECLARED
TextureCube<float4> glintCube : register(t1);    // this frame's six faces (cubes/frame_NNNN_*.exr): R16G16B16A16_FLOAT, linear filtering
SamplerState glintCubeSampler : register(s1);
#endif
#define GLINT_CUBE_SAMPLE(d) glintCube.Sample(glintCubeSampler, d)
