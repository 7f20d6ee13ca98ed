xof 0303txt 0032
MBterial hair {
 0.8;0.8;0.8;1.0;;
 5.0;
 0.0;0.0;0.0;;
 0.0;0.0;0.0;;
 TextureFilename { "tex.png"; }
}
Frame hair_frame {
 FrameTransformMatrix { 2.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;; }
 Mesh tri {
  3;
  0.0;0.0;0.0;,
  1.0;0.0;0.0;,
  0.0;1.0;0.0;;
  1;
  3;0,1,2;;
  MeshNormals { 1; 0.0;0.0;1.0;; 1; 3;0,0,0;; }
  MeshTextureCoords { 3; 0.0;0.0;, 1.0;0.0;, 0.0;1.0;; }
  MeshMaterialList { 1; 1; 0;;ai{h r} }
 }
}
