// ==== skinned_2_bones.p0: not expressible on 110
// samples/skinning.fx:6:10: error[G0102]: the non-square matrix type 'float4x3' cannot be expressed in GLSL 110
// ==== skinned_4_bones.p0: not expressible on 110
// samples/skinning.fx:6:10: error[G0102]: the non-square matrix type 'float4x3' cannot be expressed in GLSL 110
