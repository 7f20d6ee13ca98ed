# The Glint Highlight editor plugin (addons/glint/plugin.cfg): adds the node type
# GlintHighlight (a MeshInstance with glint_highlight.gd) to the Create Node dialog.
tool
extends EditorPlugin

func _enter_tree():
	add_custom_type("GlintHighlight", "MeshInstance", preload("glint_highlight.gd"), null)

func _exit_tree():
	remove_custom_type("GlintHighlight")
