// Glint highlight: the Code of an Unreal material Custom node (glint export --target hlsl;
// docs/engines.md, "Unreal"). UNTESTED IN UNREAL: only compiled and run as HLSL elsewhere.
//   Output Type: CMOT Float 3.  Include File Paths: the virtual path of GlintHighlight.ush
//   (e.g. /Project/Glint/GlintHighlight.ush after mapping a shader folder).
//   Inputs, all in the mesh's Glint model frame (+Y up, the character faces +Z):
//     Position (float3), Normal (float3), Eye (float3: the camera position),
//     Light (float4: (position, 1) point or (direction it travels, 0) directional),
//     Frame (float: the row of glint_data.exr, 0 = the first exported frame),
//     HighlightOnly (float: > 0.5 gives the highlight term alone),
//     Masks (Texture Object: glint_masks.png), Data (Texture Object: glint_data.exr).
glintLoadFrame(Data, Frame);
float3 n = normalize(Normal);
float4 map = glintHighlight(Masks, Position, n, Eye, Light);   // once: see glintShadeMap
return HighlightOnly > 0.5 ? map.rgb : glintShadeMap(Masks, Position, n, Light, map);
