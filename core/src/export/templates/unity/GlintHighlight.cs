// Glint highlight for Unity (glint export --target hlsl; docs/engines.md). Generated:
// do not edit. UNTESTED in Unity. Attach to the character's renderer whose material uses
// the shader "Glint/Highlight"; assign glint_params.json (a TextAsset) to Parameters.
// Every frame it puts the data block of the shot's frame (the timeline's time x fps, held
// at the first and last exported frames) into the material's glintData.
using UnityEngine;

[ExecuteAlways]
[RequireComponent(typeof(Renderer))]
public class GlintHighlight : MonoBehaviour {
    public TextAsset parameters;     // glint_params.json
    public float framesPerSecond = 24f;
    public int firstFrameAtTimeZero = 1;

    [System.Serializable] class Frame { public int frame; public float[] data; }
    [System.Serializable] class Package { public int data_vec4s; public Frame[] frames; }

    Package package;
    Vector4[] block;

    void OnEnable() {
        package = parameters != null ? JsonUtility.FromJson<Package>(parameters.text) : null;
        block = package != null ? new Vector4[package.data_vec4s] : null;
    }

    void Update() {
        if (package == null || package.frames == null || package.frames.Length == 0) return;
        int want = firstFrameAtTimeZero + Mathf.FloorToInt(Time.time * framesPerSecond + 0.5f);
        Frame f = package.frames[0];
        foreach (Frame c in package.frames) if (c.frame <= want) f = c;
        for (int i = 0; i < block.Length; ++i)
            block[i] = new Vector4(f.data[4 * i], f.data[4 * i + 1], f.data[4 * i + 2], f.data[4 * i + 3]);
        GetComponent<Renderer>().sharedMaterial.SetVectorArray("glintData", block);
    }
}
