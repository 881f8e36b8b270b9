#include "core/io/fbx_writer.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>

#include "core/io/fbx_binary.h"

namespace mar {
namespace {

using fbx::Node;
constexpr double kPiD = 3.14159265358979323846;
constexpr double kCm = 100.0;  // metres -> centimetres, FBX's unit with UnitScaleFactor 1

double nearestWrap(double a, double near) {  // a + 2*pi*k closest to near
    return a + 2.0 * kPiD * std::round((near - a) / (2.0 * kPiD));
}

// One "P" record of a Properties70 block: name, type, label, flags, then the values.
Node& P(Node& props70, const char* name, const char* type, const char* label, const char* flags) {
    Node& p = props70.add("P");
    p.prop(fbx::str(name)).prop(fbx::str(type)).prop(fbx::str(label)).prop(fbx::str(flags));
    return p;
}
void pInt(Node& n, const char* name, const char* type, int32_t v) { P(n, name, type, type == std::string("int") ? "Integer" : "", "").prop(fbx::i32(v)); }
void pDouble(Node& n, const char* name, double v) { P(n, name, "double", "Number", "").prop(fbx::f64(v)); }
void pTime(Node& n, const char* name, int64_t v) { P(n, name, "KTime", "Time", "").prop(fbx::i64(v)); }
void pVec(Node& n, const char* name, const char* type, const char* label, const char* flags, double x, double y, double z) {
    P(n, name, type, label, flags).prop(fbx::f64(x)).prop(fbx::f64(y)).prop(fbx::f64(z));
}
void single(Node& parent, const char* name, fbx::Property p) { parent.add(name).prop(std::move(p)); }

std::vector<double> matrix(const mat4& a) {  // FBX stores 4x4 column-major, as glm does
    std::vector<double> m(16);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[4 * c + r] = a[c][r];
    return m;
}

int32_t timeMode(float fps) {  // FbxTime::EMode
    struct { float fps; int32_t mode; } table[] = {{120, 1}, {100, 2}, {60, 3}, {50, 4}, {48, 5}, {30, 6},
                                                   {25, 10}, {24, 11}, {1000, 12}, {96, 15}, {72, 16}};
    for (auto& t : table)
        if (std::fabs(fps - t.fps) < 1e-4f) return t.mode;
    return 14;  // eCustom: CustomFrameRate holds the rate
}

struct Ids {
    int64_t next = 1000000;
    int64_t operator()() { return next++; }
};

Node model(int64_t id, const std::string& name, const char* cls, const vec3& t, const quat& r = quat(1, 0, 0, 0),
           const vec3& sc = vec3(1.0f)) {
    Node n("Model");
    n.prop(fbx::i64(id)).prop(fbx::str(fbx::objectName(name, "Model"))).prop(fbx::str(cls));
    single(n, "Version", fbx::i32(232));
    Node& p = n.add("Properties70");
    pInt(p, "RotationOrder", "enum", 0);   // eEulerXYZ
    pInt(p, "InheritType", "enum", 1);
    pInt(p, "DefaultAttributeIndex", "int", 0);
    const vec3 e = r == quat(1, 0, 0, 0) ? vec3(0.0f) : fbxEulerXYZ(r);
    pVec(p, "Lcl Translation", "Lcl Translation", "", "A", t.x, t.y, t.z);
    pVec(p, "Lcl Rotation", "Lcl Rotation", "", "A", e.x, e.y, e.z);
    pVec(p, "Lcl Scaling", "Lcl Scaling", "", "A", sc.x, sc.y, sc.z);
    single(n, "Shading", fbx::boolProp(true));
    single(n, "Culling", fbx::str("CullingOff"));
    return n;
}

void connect(Node& c, int64_t child, int64_t parent) {
    c.add("C").prop(fbx::str("OO")).prop(fbx::i64(child)).prop(fbx::i64(parent));
}
void connectProp(Node& c, int64_t child, int64_t parent, const char* prop) {
    c.add("C").prop(fbx::str("OP")).prop(fbx::i64(child)).prop(fbx::i64(parent)).prop(fbx::str(prop));
}

}  // namespace

vec3 fbxEulerXYZ(const quat& qf, const vec3& nearDeg) {
    const double w = qf.w, x = qf.x, y = qf.y, z = qf.z;
    const double n2 = w * w + x * x + y * y + z * z;
    const double s = n2 > 0.0 ? 2.0 / n2 : 0.0;
    const double m00 = 1 - s * (y * y + z * z), m01 = s * (x * y - w * z);
    const double m10 = s * (x * y + w * z), m11 = 1 - s * (x * x + z * z);
    const double m20 = s * (x * z - w * y), m21 = s * (y * z + w * x), m22 = 1 - s * (x * x + y * y);
    const double na = nearDeg.x * kPiD / 180.0, nb = nearDeg.y * kPiD / 180.0, nc = nearDeg.z * kPiD / 180.0;
    // M = Rz(c) Ry(b) Rx(a): M20 = -sin b, M21 = cos b sin a, M22 = cos b cos a, M10 = cos b sin c, M00 = cos b cos c.
    const double sb = std::clamp(-m20, -1.0, 1.0);
    double a, b, c;
    if (std::sqrt(m21 * m21 + m22 * m22) < 1e-6) {
        // Gimbal lock (b = +-90): only a - c (or a + c) is defined; keep c where it was.
        b = sb > 0 ? kPiD / 2 : -kPiD / 2;
        c = nc;
        a = sb > 0 ? c + std::atan2(m01, m11) : -c + std::atan2(-m01, m11);
        a = nearestWrap(a, na);
        b = nearestWrap(b, nb);
    } else {
        const double a1 = std::atan2(m21, m22), b1 = std::asin(sb), c1 = std::atan2(m10, m00);
        // The other triple of the same rotation: (a + pi, pi - b, c + pi).
        double cand[2][3] = {{a1, b1, c1}, {a1 + kPiD, kPiD - b1, c1 + kPiD}};
        double best = 1e300;
        a = b = c = 0;
        for (auto& t : cand) {
            const double ta = nearestWrap(t[0], na), tb = nearestWrap(t[1], nb), tc = nearestWrap(t[2], nc);
            const double d = (ta - na) * (ta - na) + (tb - nb) * (tb - nb) + (tc - nc) * (tc - nc);
            if (d < best) { best = d; a = ta; b = tb; c = tc; }
        }
    }
    return vec3(float(a * 180.0 / kPiD), float(b * 180.0 / kPiD), float(c * 180.0 / kPiD));
}

quat fromFbxEulerXYZ(const vec3& deg) {
    return axisAngle(vec3(0, 0, 1), deg2rad(deg.z)) * axisAngle(vec3(0, 1, 0), deg2rad(deg.y)) *
           axisAngle(vec3(1, 0, 0), deg2rad(deg.x));
}

Result<std::vector<uint8_t>> fbxBytes(const Motion& m, const BodyMesh& body) {
    using R = Result<std::vector<uint8_t>>;
    if (Status s = m.validate(); !s) return R::error(s.code(), "cannot export FBX: " + s.message());
    if (Status s = body.validate(); !s) return R::error(s.code(), "cannot export FBX: body: " + s.message());
    if (body.numTriangles() == 0) return R::error(Code::InvalidArgument, "cannot export FBX: the body mesh has no triangles");
    // The body as a rig in centimetres: rest bones are pure translations, the bind is the rest pose.
    const Skeleton& sk = body.skeleton;
    const auto restWorld = sk.restPositions();
    const vec3 rootShift = sk.offsets[0] - m.skeleton.offsets[0];
    const float cm = float(kCm);
    FbxRig rig;
    rig.bones.resize(kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
        FbxBone& b = rig.bones[j];
        b.name = jointName(j);
        b.parent = j == 0 ? -1 : jointParent(j);
        b.t = sk.offsets[j] * cm;
        b.bind[3] = vec4(restWorld[j] * cm, 1.0f);  // set directly: -0.0 stays -0.0, as the file always had
        b.bindInverse[3] = vec4(-restWorld[j] * cm, 1.0f);
    }
    rig.positions = body.positions;
    rig.positionScale = kCm;
    rig.normals = body.normals;
    rig.indices.assign(body.indices.begin(), body.indices.end());
    rig.vertexBones.resize(body.numVertices());
    rig.vertexWeights.resize(body.numVertices());
    for (size_t v = 0; v < body.numVertices(); ++v)
        for (int k = 0; k < 4; ++k) {
            rig.vertexBones[v][k] = body.joints[v][k];
            rig.vertexWeights[v][k] = body.weights[v][k];
        }
    rig.unitScaleFactor = 1.0;
    rig.fps = m.fps;
    rig.frames = m.numFrames();
    rig.rot.assign(kNumJoints, std::vector<quat>(m.numFrames()));
    for (int j = 0; j < kNumJoints; ++j) {
        rig.rotBones.push_back(j);
        for (int f = 0; f < m.numFrames(); ++f) rig.rot[j][f] = m.frames[f].rot[j];
    }
    rig.transBone = 0;
    for (int f = 0; f < m.numFrames(); ++f) rig.trans.push_back((m.frames[f].root + rootShift) * cm);
    return fbxRigBytes(rig);
}

Result<std::vector<uint8_t>> fbxRigBytes(const FbxRig& rig) {
    using R = Result<std::vector<uint8_t>>;
    const int NB = static_cast<int>(rig.bones.size());
    const size_t NV = rig.positions.size();
    if (NB == 0) return R::error(Code::InvalidArgument, "cannot export FBX: no bones");
    if (rig.frames < 1 || !(rig.fps > 0.0f)) return R::error(Code::InvalidArgument, "cannot export FBX: no frames or no frame rate");
    if (rig.indices.empty() || rig.indices.size() % 3) return R::error(Code::InvalidArgument, "cannot export FBX: the mesh has no triangles");
    if (rig.vertexBones.size() != NV || rig.vertexWeights.size() != NV || (!rig.normals.empty() && rig.normals.size() != NV))
        return R::error(Code::InvalidArgument, "cannot export FBX: per-vertex data sizes differ");
    if (NV > 0x7fffffffu / 4 || size_t(rig.frames) > 0x7fffffffu / 8)
        return R::error(Code::OutOfRange, "cannot export FBX: mesh or motion too large");
    for (uint32_t i : rig.indices)
        if (i >= NV) return R::error(Code::InvalidArgument, "cannot export FBX: triangle index out of range");
    for (int b = 0; b < NB; ++b)
        if (rig.bones[b].parent >= b) return R::error(Code::InvalidArgument, "cannot export FBX: bones must list parents first");
    if (rig.rot.size() != rig.rotBones.size() || rig.trans.size() != size_t(rig.frames) || rig.transBone < 0 || rig.transBone >= NB)
        return R::error(Code::InvalidArgument, "cannot export FBX: animation does not match the bones");
    for (size_t k = 0; k < rig.rotBones.size(); ++k)
        if (rig.rotBones[k] < 0 || rig.rotBones[k] >= NB || rig.rot[k].size() != size_t(rig.frames))
            return R::error(Code::InvalidArgument, "cannot export FBX: animation does not match the bones");
    try {
        const int F = rig.frames;
        const int NR = static_cast<int>(rig.rotBones.size());
        int NC = 0;
        for (const FbxBone& b : rig.bones) NC += b.limb && b.cluster;
        const int64_t lastTick = std::llround(double(F - 1) * double(kFbxTicksPerSecond) / double(rig.fps));
        std::vector<int64_t> keyTimes(F);
        for (int f = 0; f < F; ++f) keyTimes[f] = std::llround(double(f) * double(kFbxTicksPerSecond) / double(rig.fps));

        Ids ids;
        const int64_t geomId = ids(), meshModelId = ids(), materialId = ids(), skinId = ids(), poseId = ids();
        const int64_t stackId = ids(), layerId = ids(), docId = ids();
        std::vector<int64_t> boneId(NB), attrId(NB), clusterId(NB), rotNodeId(NB);
        for (int j = 0; j < NB; ++j) {
            boneId[j] = ids();
            attrId[j] = ids();
            clusterId[j] = ids();
            rotNodeId[j] = ids();
        }
        const int64_t transNodeId = ids();

        std::vector<Node> top;
        // --- header
        {
            Node& h = top.emplace_back("FBXHeaderExtension");
            single(h, "FBXHeaderVersion", fbx::i32(1003));
            single(h, "FBXVersion", fbx::i32(7400));
            single(h, "EncryptionType", fbx::i32(0));
            std::time_t now = std::time(nullptr);
            std::tm tm{};
            gmtime_r(&now, &tm);
            Node& ts = h.add("CreationTimeStamp");
            single(ts, "Version", fbx::i32(1000));
            single(ts, "Year", fbx::i32(tm.tm_year + 1900));
            single(ts, "Month", fbx::i32(tm.tm_mon + 1));
            single(ts, "Day", fbx::i32(tm.tm_mday));
            single(ts, "Hour", fbx::i32(tm.tm_hour));
            single(ts, "Minute", fbx::i32(tm.tm_min));
            single(ts, "Second", fbx::i32(tm.tm_sec));
            single(ts, "Millisecond", fbx::i32(0));
            single(h, "Creator", fbx::str("Marionette"));
            // The fixed FileId / CreationTime pair that matches the fixed footer id (as Blender writes).
            static const uint8_t kFileId[16] = {0x28, 0xb3, 0x2a, 0xeb, 0xb6, 0x24, 0xcc, 0xc2,
                                                0xbf, 0xc8, 0xb0, 0x2a, 0xa9, 0x2b, 0xfc, 0xf1};
            top.emplace_back("FileId").prop(fbx::raw(std::vector<uint8_t>(kFileId, kFileId + 16)));
            top.emplace_back("CreationTime").prop(fbx::str("1970-01-01 10:00:00:000"));
            top.emplace_back("Creator").prop(fbx::str("Marionette"));
        }
        // --- global settings
        {
            Node& g = top.emplace_back("GlobalSettings");
            single(g, "Version", fbx::i32(1000));
            Node& p = g.add("Properties70");
            pInt(p, "UpAxis", "int", 1);
            pInt(p, "UpAxisSign", "int", 1);
            pInt(p, "FrontAxis", "int", 2);
            pInt(p, "FrontAxisSign", "int", 1);
            pInt(p, "CoordAxis", "int", 0);
            pInt(p, "CoordAxisSign", "int", 1);
            pInt(p, "OriginalUpAxis", "int", 1);
            pInt(p, "OriginalUpAxisSign", "int", 1);
            pDouble(p, "UnitScaleFactor", rig.unitScaleFactor);
            pDouble(p, "OriginalUnitScaleFactor", rig.unitScaleFactor);
            pVec(p, "AmbientColor", "ColorRGB", "Color", "", 0, 0, 0);
            P(p, "DefaultCamera", "KString", "", "").prop(fbx::str("Producer Perspective"));
            pInt(p, "TimeMode", "enum", timeMode(rig.fps));
            pInt(p, "TimeProtocol", "enum", 2);
            pInt(p, "SnapOnFrameMode", "enum", 0);
            pTime(p, "TimeSpanStart", 0);
            pTime(p, "TimeSpanStop", lastTick);
            pDouble(p, "CustomFrameRate", rig.fps);
        }
        // --- documents, references
        {
            Node& d = top.emplace_back("Documents");
            single(d, "Count", fbx::i32(1));
            Node& doc = d.add("Document");
            doc.prop(fbx::i64(docId)).prop(fbx::str("Scene")).prop(fbx::str("Scene"));
            Node& p = doc.add("Properties70");
            P(p, "SourceObject", "object", "", "");
            P(p, "ActiveAnimStackName", "KString", "", "").prop(fbx::str("Take 001"));
            single(doc, "RootNode", fbx::i64(0));
            top.emplace_back("References");
        }
        // --- definitions
        {
            Node& d = top.emplace_back("Definitions");
            single(d, "Version", fbx::i32(100));
            const std::pair<const char*, int> types[] = {
                {"GlobalSettings", 1}, {"Model", NB + 1}, {"NodeAttribute", NB},
                {"Geometry", 1}, {"Material", 1}, {"Deformer", NC + 1}, {"Pose", 1},
                {"AnimationStack", 1}, {"AnimationLayer", 1}, {"AnimationCurveNode", NR + 1},
                {"AnimationCurve", 3 * (NR + 1)}};
            int total = 0;
            for (auto& t : types) total += t.second;
            single(d, "Count", fbx::i32(total));
            for (auto& t : types) {
                Node& o = d.add("ObjectType");
                o.prop(fbx::str(t.first));
                single(o, "Count", fbx::i32(t.second));
            }
        }
        // --- objects
        Node& objs = top.emplace_back("Objects");
        {
            Node& g = objs.add("Geometry");
            g.prop(fbx::i64(geomId)).prop(fbx::str(fbx::objectName(rig.meshName, "Geometry"))).prop(fbx::str("Mesh"));
            g.add("Properties70");
            single(g, "GeometryVersion", fbx::i32(124));
            std::vector<double> verts, normals;
            verts.reserve(NV * 3);
            for (const vec3& v : rig.positions) {
                verts.push_back(v.x * rig.positionScale);
                verts.push_back(v.y * rig.positionScale);
                verts.push_back(v.z * rig.positionScale);
            }
            for (const vec3& n : rig.normals) { normals.push_back(n.x); normals.push_back(n.y); normals.push_back(n.z); }
            std::vector<int32_t> poly(rig.indices.begin(), rig.indices.end());
            for (size_t i = 2; i < poly.size(); i += 3) poly[i] = -poly[i] - 1;  // last corner of a polygon: -(i+1)
            single(g, "Vertices", fbx::f64Array(verts));
            single(g, "PolygonVertexIndex", fbx::i32Array(poly));
            if (normals.size() == verts.size()) {
                Node& ln = g.add("LayerElementNormal");
                ln.prop(fbx::i32(0));
                single(ln, "Version", fbx::i32(101));
                single(ln, "Name", fbx::str(""));
                single(ln, "MappingInformationType", fbx::str("ByVertice"));
                single(ln, "ReferenceInformationType", fbx::str("Direct"));
                single(ln, "Normals", fbx::f64Array(normals));
            }
            Node& lm = g.add("LayerElementMaterial");
            lm.prop(fbx::i32(0));
            single(lm, "Version", fbx::i32(101));
            single(lm, "Name", fbx::str(""));
            single(lm, "MappingInformationType", fbx::str("AllSame"));
            single(lm, "ReferenceInformationType", fbx::str("IndexToDirect"));
            single(lm, "Materials", fbx::i32Array({0}));
            Node& layer = g.add("Layer");
            layer.prop(fbx::i32(0));
            single(layer, "Version", fbx::i32(100));
            if (normals.size() == verts.size()) {
                Node& le = layer.add("LayerElement");
                single(le, "Type", fbx::str("LayerElementNormal"));
                single(le, "TypedIndex", fbx::i32(0));
            }
            Node& le = layer.add("LayerElement");
            single(le, "Type", fbx::str("LayerElementMaterial"));
            single(le, "TypedIndex", fbx::i32(0));
        }
        objs.children.push_back(model(meshModelId, rig.meshName, "Mesh", vec3(0.0f)));
        {
            Node& mat = objs.add("Material");
            mat.prop(fbx::i64(materialId)).prop(fbx::str(fbx::objectName(rig.meshName, "Material"))).prop(fbx::str(""));
            single(mat, "Version", fbx::i32(102));
            single(mat, "ShadingModel", fbx::str("phong"));
            single(mat, "MultiLayer", fbx::i32(0));
            Node& p = mat.add("Properties70");
            pVec(p, "DiffuseColor", "Color", "", "A", 0.8, 0.75, 0.7);
        }
        for (int j = 0; j < NB; ++j) {
            const FbxBone& b = rig.bones[j];
            Node& a = objs.add("NodeAttribute");
            a.prop(fbx::i64(attrId[j])).prop(fbx::str(fbx::objectName(b.name, "NodeAttribute"))).prop(fbx::str(b.limb ? "LimbNode" : "Null"));
            if (b.limb) {
                pDouble(a.add("Properties70"), "Size", 10.0);
                single(a, "TypeFlags", fbx::str("Skeleton"));
            } else {
                a.add("Properties70");
                single(a, "TypeFlags", fbx::str("Null"));
            }
            objs.children.push_back(model(boneId[j], b.name, b.limb ? "LimbNode" : "Null", b.t, b.r, b.s));
        }
        // Skin: one cluster per limb with its vertices (mesh at identity).
        {
            Node& skin = objs.add("Deformer");
            skin.prop(fbx::i64(skinId)).prop(fbx::str(fbx::objectName("Skin", "Deformer"))).prop(fbx::str("Skin"));
            single(skin, "Version", fbx::i32(101));
            single(skin, "Link_DeformAcuracy", fbx::f64(50.0));
            single(skin, "SkinningType", fbx::str("Linear"));
            std::vector<std::vector<int32_t>> idx(NB);
            std::vector<std::vector<double>> wts(NB);
            for (size_t v = 0; v < NV; ++v)
                for (int k = 0; k < 4; ++k) {
                    const float w = rig.vertexWeights[v][k];
                    const int b = rig.vertexBones[v][k];
                    if (w > 0.0f && b >= 0 && b < NB && rig.bones[b].limb && rig.bones[b].cluster) {
                        idx[b].push_back(static_cast<int32_t>(v));
                        wts[b].push_back(w);
                    }
                }
            for (int j = 0; j < NB; ++j) {
                if (!rig.bones[j].limb || !rig.bones[j].cluster) continue;
                Node& c = objs.add("Deformer");
                c.prop(fbx::i64(clusterId[j])).prop(fbx::str(fbx::objectName(rig.bones[j].name, "SubDeformer"))).prop(fbx::str("Cluster"));
                single(c, "Version", fbx::i32(100));
                c.add("UserData").prop(fbx::str("")).prop(fbx::str(""));
                if (!idx[j].empty()) {
                    single(c, "Indexes", fbx::i32Array(idx[j]));
                    single(c, "Weights", fbx::f64Array(wts[j]));
                }
                // Stored in bone space, as Blender's exporter writes them and its importer reads them
                // (bind = TransformLink x Transform): Transform = inverse(bone bind) x mesh matrix,
                // TransformLink = the bone's bind (rest) matrix, TransformAssociateModel = the matrix
                // of the model the bones hang under (the scene root). The mesh is at the identity.
                single(c, "Transform", fbx::f64Array(matrix(rig.bones[j].bindInverse)));
                single(c, "TransformLink", fbx::f64Array(matrix(rig.bones[j].bind)));
                single(c, "TransformAssociateModel", fbx::f64Array(matrix(mat4(1.0f))));
            }
        }
        {
            Node& pose = objs.add("Pose");
            pose.prop(fbx::i64(poseId)).prop(fbx::str(fbx::objectName("BindPose", "Pose"))).prop(fbx::str("BindPose"));
            single(pose, "Type", fbx::str("BindPose"));
            single(pose, "Version", fbx::i32(100));
            single(pose, "NbPoseNodes", fbx::i32(NC + 1));
            Node& pm = pose.add("PoseNode");
            single(pm, "Node", fbx::i64(meshModelId));
            single(pm, "Matrix", fbx::f64Array(matrix(mat4(1.0f))));
            for (int j = 0; j < NB; ++j) {
                if (!rig.bones[j].limb || !rig.bones[j].cluster) continue;
                Node& pn = pose.add("PoseNode");
                single(pn, "Node", fbx::i64(boneId[j]));
                single(pn, "Matrix", fbx::f64Array(matrix(rig.bones[j].bind)));
            }
        }
        // --- animation
        auto timeProps = [&](Node& p) {
            pTime(p, "LocalStart", 0);
            pTime(p, "LocalStop", lastTick);
            pTime(p, "ReferenceStart", 0);
            pTime(p, "ReferenceStop", lastTick);
        };
        {
            Node& st = objs.add("AnimationStack");
            st.prop(fbx::i64(stackId)).prop(fbx::str(fbx::objectName("Take 001", "AnimStack"))).prop(fbx::str(""));
            timeProps(st.add("Properties70"));
            Node& layer = objs.add("AnimationLayer");
            layer.prop(fbx::i64(layerId)).prop(fbx::str(fbx::objectName("BaseLayer", "AnimLayer"))).prop(fbx::str(""));
            layer.add("Properties70");  // assimp requires the layer to have a scope, even an empty one
        }
        Node conns("Connections");
        auto curveNode = [&](int64_t id, const char* name, const std::array<std::vector<float>, 3>& vals, int64_t target, const char* targetProp) {
            Node& cn = objs.add("AnimationCurveNode");
            cn.prop(fbx::i64(id)).prop(fbx::str(fbx::objectName(name, "AnimCurveNode"))).prop(fbx::str(""));
            Node& p = cn.add("Properties70");
            static const char* kAxes[3] = {"d|X", "d|Y", "d|Z"};
            for (int a = 0; a < 3; ++a) P(p, kAxes[a], "Number", "", "A").prop(fbx::f64(vals[a][0]));
            connect(conns, id, layerId);
            connectProp(conns, id, target, targetProp);
            for (int a = 0; a < 3; ++a) {
                const int64_t cid = ids();
                Node& c = objs.add("AnimationCurve");
                c.prop(fbx::i64(cid)).prop(fbx::str(fbx::objectName("", "AnimCurve"))).prop(fbx::str(""));
                single(c, "Default", fbx::f64(vals[a][0]));
                single(c, "KeyVer", fbx::i32(4008));
                single(c, "KeyTime", fbx::i64Array(keyTimes));
                single(c, "KeyValueFloat", fbx::f32Array(vals[a]));
                single(c, "KeyAttrFlags", fbx::i32Array({0x00000004}));  // linear interpolation, all keys
                single(c, "KeyAttrDataFloat", fbx::f32Array({0.0f, 0.0f, 0.0f, 0.0f}));
                single(c, "KeyAttrRefCount", fbx::i32Array({F}));
                connectProp(conns, cid, id, kAxes[a]);
            }
        };
        // Connections: hierarchy first, then skin, then animation (added by curveNode).
        connect(conns, meshModelId, 0);
        connect(conns, geomId, meshModelId);
        connect(conns, materialId, meshModelId);
        connect(conns, skinId, geomId);
        for (int j = 0; j < NB; ++j) {
            const FbxBone& b = rig.bones[j];
            connect(conns, boneId[j], b.parent < 0 ? 0 : boneId[b.parent]);
            connect(conns, attrId[j], boneId[j]);
            if (b.limb && b.cluster) {
                connect(conns, clusterId[j], skinId);
                connect(conns, boneId[j], clusterId[j]);
            }
        }
        connect(conns, layerId, stackId);
        for (int k = 0; k < NR; ++k) {
            const int j = rig.rotBones[k];
            std::array<std::vector<float>, 3> e;
            for (auto& v : e) v.reserve(F);
            vec3 prev(0.0f);
            for (int f = 0; f < F; ++f) {
                prev = fbxEulerXYZ(rig.rot[k][f], prev);
                for (int a = 0; a < 3; ++a) e[a].push_back(prev[a]);
            }
            curveNode(rotNodeId[j], "R", e, boneId[j], "Lcl Rotation");
        }
        {
            std::array<std::vector<float>, 3> t;
            for (int f = 0; f < F; ++f)
                for (int a = 0; a < 3; ++a) t[a].push_back(rig.trans[f][a]);
            curveNode(transNodeId, "T", t, boneId[rig.transBone], "Lcl Translation");
        }
        top.push_back(std::move(conns));
        {
            Node& tk = top.emplace_back("Takes");
            single(tk, "Current", fbx::str("Take 001"));
            Node& t = tk.add("Take");
            t.prop(fbx::str("Take 001"));
            single(t, "FileName", fbx::str("Take_001.tak"));
            t.add("LocalTime").prop(fbx::i64(0)).prop(fbx::i64(lastTick));
            t.add("ReferenceTime").prop(fbx::i64(0)).prop(fbx::i64(lastTick));
        }
        return fbx::encode(top);
    } catch (const std::exception& e) {
        return R::error(Code::Internal, std::string("cannot export FBX: ") + e.what());
    }
}


Status writeFbx(const Motion& m, const BodyMesh& body, const std::filesystem::path& out) {
    auto bytes = fbxBytes(m, body);
    if (!bytes) return bytes.status();
    std::ofstream f(out, std::ios::binary | std::ios::trunc);
    if (!f) return Status::error(Code::Io, "cannot open '" + out.string() + "' for writing");
    f.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
    f.close();
    if (!f) return Status::error(Code::Io, "cannot write '" + out.string() + "' (disk full?)");
    return Status::ok();
}

}  // namespace mar
