#version 330 core
// Mannequin material: three-point lighting over a hemisphere ambient, soft specular, rim.
in vec3 vWorldPos;
in vec3 vNormal;
flat in int vPart;

uniform vec3 uEye;
uniform vec3 uBaseColor;      // linear RGB
uniform float uAlpha;
uniform int uUsePartColors;
uniform vec3 uPartColors[7];  // linear RGB per body part (root, spine, head, arms, legs)

out vec4 fragColor;

vec3 toSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

void main() {
    vec3 n = normalize(vNormal);
    vec3 v = normalize(uEye - vWorldPos);
    if (dot(n, v) < 0.0) n = -n;  // seen from inside (clipped geometry): keep it lit
    vec3 base = uUsePartColors != 0 ? uPartColors[clamp(vPart, 0, 6)] : uBaseColor;

    vec3 keyDir = normalize(vec3(0.55, 0.8, 0.65));
    vec3 fillDir = normalize(vec3(-0.7, 0.35, 0.45));
    vec3 rimDir = normalize(vec3(-0.2, 0.5, -0.9));
    vec3 keyCol = vec3(1.0, 0.95, 0.88) * 1.6;
    vec3 fillCol = vec3(0.65, 0.75, 1.0) * 0.55;
    vec3 rimCol = vec3(1.0, 1.0, 1.0) * 0.9;

    float hemi = 0.5 + 0.5 * n.y;
    vec3 ambient = mix(vec3(0.10, 0.09, 0.08), vec3(0.30, 0.34, 0.40), hemi);
    // Cheap ambient occlusion towards the ground: the soles and lower legs sit in shade.
    float ao = mix(0.55, 1.0, smoothstep(0.0, 0.5, vWorldPos.y));

    vec3 col = base * ambient * ao;
    col += base * keyCol * max(dot(n, keyDir), 0.0);
    col += base * fillCol * max(dot(n, fillDir), 0.0);
    vec3 h = normalize(keyDir + v);
    col += keyCol * 0.18 * pow(max(dot(n, h), 0.0), 48.0);
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
    col += rimCol * rim * max(dot(n, rimDir) + 0.35, 0.0) * 0.45;

    fragColor = vec4(toSrgb(col * 0.8), uAlpha);
}
