uniform samplerCube glintCube;                // this frame's six faces: sRGB texture (GL_SRGB8_ALPHA8), linear filtering
#define GLINT_CUBE_SAMPLE(d) texture(glintCube, d)
