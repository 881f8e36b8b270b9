#version 330 core
// GPU linear-blend skinning: must agree with mar::skinCPU (core/body/body_mesh.cpp).
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in uvec4 aJoints;
layout(location = 3) in vec4 aWeights;
layout(location = 4) in float aPart;

uniform mat4 uJoints[24];
uniform mat4 uViewProj;

out vec3 vWorldPos;
out vec3 vNormal;
flat out int vPart;

void main() {
    mat4 skin = uJoints[aJoints.x] * aWeights.x + uJoints[aJoints.y] * aWeights.y +
                uJoints[aJoints.z] * aWeights.z + uJoints[aJoints.w] * aWeights.w;
    vec4 world = skin * vec4(aPos, 1.0);
    vWorldPos = world.xyz;
    vNormal = mat3(skin) * aNormal;
    vPart = int(aPart + 0.5);
    gl_Position = uViewProj * world;
}
