"""Cg sources the RetroArch chain tests share: a pass's vertex program (frame and LUT
texture coordinates through), a pass that copies its input, and the uniform structs RetroArch's
Cg driver fills."""

VERTEX = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0, float2 lut : TEXCOORD1,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0,
                 out float2 oLut : TEXCOORD1)
{
    oPos = mul(modelViewProj, position);
    oTex = tex;
    oLut = lut;
}
"""
INPUT = """
struct input { float2 video_size; float2 texture_size; float2 output_size;
               float frame_count; float frame_direction; };
struct tex_info { float2 video_size; float2 texture_size; sampler2D texture; };
"""

#: a pass that draws its input as it is
COPY = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0)
{
    oPos = mul(modelViewProj, position);
    oTex = tex;
}
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s : TEXUNIT0) : COLOR
{
    return tex2D(s, tex);
}
"""
