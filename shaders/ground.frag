#version 330 core
// Ground: anti-aliased metre grid fading with distance, plus a soft contact shadow cast by the
// body's bones (capsules above the floor darken it by their height-dependent footprint).
in vec3 vWorldPos;
in vec2 vScreen;

uniform int uBackground;
uniform vec3 uSkyTop;
uniform vec3 uSkyBottom;
uniform vec3 uFloorColor;
uniform vec3 uGridCenter;
uniform int uNumBones;
uniform vec3 uBoneA[48];
uniform vec3 uBoneB[48];
uniform float uBoneR[48];
uniform int uShadow;
uniform vec4 uShadowBounds;   // xz centre and radius of the casters' footprint (skip the loop outside)
uniform int uGrid;

out vec4 fragColor;

float gridLine(vec2 p, float spacing, float width) {
    vec2 g = abs(fract(p / spacing - 0.5) - 0.5) * spacing;
    vec2 w = fwidth(p) * width;
    vec2 l = 1.0 - smoothstep(vec2(0.0), w, g);
    return max(l.x, l.y);
}

// Occlusion of the floor point p by a bone segment a-b of radius r.
float boneShadow(vec2 p, vec3 a, vec3 b, float r) {
    vec2 ab = b.xz - a.xz;
    float t = clamp(dot(p - a.xz, ab) / max(dot(ab, ab), 1e-6), 0.0, 1.0);
    vec3 q = mix(a, b, t);
    float h = max(q.y, 0.0);
    float d = length(p - q.xz);
    float spread = r + 0.35 * h + 0.02;
    float strength = exp(-2.2 * h) ;
    return strength * (1.0 - smoothstep(0.0, spread, d)) * (0.55 + 0.45 * (1.0 - smoothstep(0.0, r + 0.1, d)));
}

void main() {
    if (uBackground != 0) {
        vec3 c = mix(uSkyBottom, uSkyTop, smoothstep(0.0, 1.0, vScreen.y));
        fragColor = vec4(c, 1.0);
        return;
    }
    vec2 p = vWorldPos.xz;
    vec3 col = uFloorColor;
    if (uGrid != 0) {
        float minor = gridLine(p, 0.25, 1.0);
        float major = gridLine(p, 1.0, 1.5);
        col = mix(col, col * 0.86, minor * 0.6);
        col = mix(col, col * 0.72, major * 0.8);
        // Axis hints: +X reddish, +Z bluish (left and forward of the rest pose).
        float ax = 1.0 - smoothstep(0.0, fwidth(p.y) * 1.5, abs(p.y));
        float az = 1.0 - smoothstep(0.0, fwidth(p.x) * 1.5, abs(p.x));
        col = mix(col, vec3(0.62, 0.33, 0.30), ax * step(0.0, p.x) * 0.7);
        col = mix(col, vec3(0.30, 0.40, 0.62), az * step(0.0, p.y) * 0.7);
    }
    if (uShadow != 0 && length(p - uShadowBounds.xy) < uShadowBounds.z) {
        float occ = 0.0;
        for (int i = 0; i < uNumBones; ++i) occ = max(occ, boneShadow(p, uBoneA[i], uBoneB[i], uBoneR[i]));
        col *= 1.0 - 0.7 * clamp(occ, 0.0, 1.0);
    }
    // Fade into the horizon colour with distance from the character.
    float dist = length(p - uGridCenter.xz);
    float fade = smoothstep(4.0, 14.0, dist);
    col = mix(col, uSkyBottom, fade);
    fragColor = vec4(col, 1.0);
}
