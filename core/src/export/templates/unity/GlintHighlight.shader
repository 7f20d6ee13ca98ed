// Glint highlight for Unity's built-in render pipeline (glint export --target hlsl;
// docs/engines.md, "Unity and Unreal"). Generated: do not edit. UNTESTED in Unity.
// Put this file next to glint_highlight.hlsl in the project's Assets; import
// glint_masks.png with sRGB off, no mipmaps, Point filtering, no compression.
Shader "Glint/Highlight" {
    Properties {
        glintMasks ("Glint masks (glint_masks.png)", 2D) = "black" {}
        _GlintHighlightOnly ("Highlight term only", Float) = 0
    }
    SubShader {
        Tags { "RenderType" = "Opaque" }
        Pass {
            Tags { "LightMode" = "ForwardBase" }
            Cull Off
            HLSLPROGRAM
            #pragma vertex vert
            #pragma fragment frag
            #include "UnityCG.cginc"
            #define GLINT_INPUTS_DECLARED
            Texture2D<float4> glintMasks;
            float4 glintData[GLINT_TEMPLATE_DATA_VEC4S];   // set by GlintHighlight.cs (Material.SetVectorArray)
            float _GlintHighlightOnly;
            #include "glint_highlight.hlsl"
            // Unity's object space is Glint's model space mirrored in x (see above).
            float3 glintFromUnity(float3 v) { return float3(-v.x, v.y, v.z); }
            struct GlintVaryings {
                float4 position : SV_POSITION;
                float3 p : TEXCOORD0;   // object space
                float3 n : TEXCOORD1;
            };
            GlintVaryings vert(appdata_base v) {
                GlintVaryings o;
                o.position = UnityObjectToClipPos(v.vertex);
                o.p = v.vertex.xyz;
                o.n = v.normal;
                return o;
            }
            float4 frag(GlintVaryings i, bool front : SV_IsFrontFace) : SV_Target {
                float3 n = normalize(i.n);
                if (!front) n = -n;   // two-sided, as Glint draws hair cards
                float3 p = glintFromUnity(i.p);
                n = glintFromUnity(n);
                float3 eye = glintFromUnity(mul(unity_WorldToObject, float4(_WorldSpaceCameraPos, 1.0)).xyz);
                // _WorldSpaceLightPos0: (direction towards the light, 0) or (position, 1).
                float4 light;
                if (_WorldSpaceLightPos0.w > 0.5)
                    light = float4(glintFromUnity(mul(unity_WorldToObject, float4(_WorldSpaceLightPos0.xyz, 1.0)).xyz), 1.0);
                else
                    light = float4(-glintFromUnity(normalize(mul((float3x3)unity_WorldToObject, _WorldSpaceLightPos0.xyz))), 0.0);
                float4 map = glintHighlight(p, n, eye, light);   // once (glintShadeMap)
                return float4(_GlintHighlightOnly > 0.5 ? map.xyz : glintShadeMap(p, n, light, map), 1.0);
            }
            ENDHLSL
        }
    }
}
