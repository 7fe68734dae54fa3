// ==== gaussian_blur.horizontal: not expressible on 100es
// samples/blur_post.fx:45:19: error[G0102]: tex2Dlod() in a fragment shader (needs GL_EXT_shader_texture_lod) cannot be expressed in GLSL 100es
// ==== gaussian_blur.vertical: not expressible on 100es
// samples/blur_post.fx:45:19: error[G0102]: tex2Dlod() in a fragment shader (needs GL_EXT_shader_texture_lod) cannot be expressed in GLSL 100es
