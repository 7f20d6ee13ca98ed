uniform samplerCube glintCube;                // this frame's six faces (cubes/frame_NNNN_*.exr): half float (GL_RGBA16F), linear, seamless filtering
#define GLINT_CUBE_SAMPLE(d) texture(glintCube, d)
