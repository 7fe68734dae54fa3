// ==== grade_posterize.p0: not expressible on 110
// samples/color_grade.fx:5:10: error[G0102]: the non-square matrix type 'float3x4' cannot be expressed in GLSL 110
// ==== grade_lut.p0: not expressible on 110
// samples/color_grade.fx:5:10: error[G0102]: the non-square matrix type 'float3x4' cannot be expressed in GLSL 110
