float4 tint = float4(1, 1, 1, 1);
