// ==== sphere_impostors.p0: not expressible on 100es
// samples/sphere_impostor.fx:29:10: error[G0102]: the pixel shader output DEPTH (gl_FragDepth) cannot be expressed in GLSL 100es
