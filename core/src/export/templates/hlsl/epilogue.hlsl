#undef vec2
#undef vec3
#undef vec4
#undef ivec2
#undef mix
#undef fract
