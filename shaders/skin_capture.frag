#version 330 core
// Paired with body.vert for transform-feedback capture of GPU-skinned positions (tests).
out vec4 fragColor;
void main() { fragColor = vec4(1.0); }
