// ==== parallax_occlusion.p0: not expressible on 100es
// samples/parallax_occlusion.fx:65:27: error[G0102]: tex2Dlod() in a fragment shader (needs GL_EXT_shader_texture_lod) cannot be expressed in GLSL 100es
