#version 330 core
// A large ground quad at y = 0 (or the full-screen background when uBackground = 1).
layout(location = 0) in vec2 aXZ;
uniform mat4 uViewProj;
uniform float uExtent;
uniform int uBackground;
out vec3 vWorldPos;
out vec2 vScreen;
void main() {
    if (uBackground != 0) {
        vScreen = aXZ * 0.5 + 0.5;
        vWorldPos = vec3(0.0);
        gl_Position = vec4(aXZ, 0.9999, 1.0);
        return;
    }
    vWorldPos = vec3(aXZ.x * uExtent, 0.0, aXZ.y * uExtent);
    vScreen = vec2(0.0);
    gl_Position = uViewProj * vec4(vWorldPos, 1.0);
}
