// ==== gbuffer.fill: not expressible on 100es
// samples/gbuffer_mrt.fx:38:18: error[G0102]: the pixel shader output COLOR1 (multiple render targets) cannot be expressed in GLSL 100es
