// ==== grade_posterize.p0: not expressible on 100es
// samples/color_grade.fx:53:16: error[G0102]: tex3D: 3D textures cannot be expressed in GLSL 100es
// ==== grade_lut.p0: not expressible on 100es
// samples/color_grade.fx:53:16: error[G0102]: tex3D: 3D textures cannot be expressed in GLSL 100es
