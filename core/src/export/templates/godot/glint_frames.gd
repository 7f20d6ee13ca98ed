# GlintFrames: the frame table of an exported Glint highlight (glint export --target godot;
# docs/engines/godot.md), saved as glint_frames.tres next to its shader and masks. Per
# frame: the shader's data block ("data"), the shot ("camera", "light", "model_matrix",
# model-local) and, baked, its cube faces ("cube"); on a skinned character the head joint
# whose bone is the model frame ("head"); the GlintHighlight node plays it.
extends Resource

export(String) var preset = ""         # the preset's name
export(String) var mode = "direct"     # "direct" or "baked"
export(String) var shader = ""         # the shader file, next to this table
export(int) var layers = 0             # the exported highlight layers
export(int) var data_vec4s = 0         # the data block's length (RGBA texels)
export(Dictionary) var mask = {}       # the masks: width, height, row0, rows (glint_params.json "mask")
export(Dictionary) var cube = {}       # baked: size, faces, bytes (glint_params.json "cube")
export(Array) var frames = []          # the frames, as glint_params.json "frames"
export(Dictionary) var head = {}       # a skinned character's head (glint_params.json "head": joint, front, bind_world); empty: none
