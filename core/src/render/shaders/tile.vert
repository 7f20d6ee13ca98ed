// The cube pass draws only the tiles of a face that some layer can reach: quads in
// normalized device coordinates.
layout(location = 0) in vec2 aPos;
void main() { gl_Position = vec4(aPos, 0.0, 1.0); }
