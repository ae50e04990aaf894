// renderer.cpp - off-screen renderer (see header). Fixed-function GL of a
// compatibility context with client-side arrays: no shaders to keep in step.
#include "renderer.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace slosh::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Interleaved vertex: position, normal.
struct Mesh {
    std::vector<float> v;  // x y z nx ny nz
    std::vector<unsigned> idx;
    void vertex(const Eigen::Vector3d &p, const Eigen::Vector3d &n)
    {
        v.insert(v.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                           static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
    }
    unsigned count() const { return static_cast<unsigned>(v.size() / 6); }
    void clear()
    {
        v.clear();
        idx.clear();
    }
};

void draw(const Mesh &m)
{
    if (m.idx.empty()) return;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), m.v.data());
    glNormalPointer(GL_FLOAT, 6 * sizeof(float), m.v.data() + 3);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(m.idx.size()), GL_UNSIGNED_INT, m.idx.data());
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

// Cylinder of radius r along local z from z0 to z1 (side, and caps if asked).
void cylinder(Mesh &m, double r, double z0, double z1, int seg, bool caps, bool inward = false)
{
    const double s = inward ? -1.0 : 1.0;
    const unsigned base = m.count();
    for (int k = 0; k <= seg; ++k) {
        const double a = 2 * kPi * k / seg, c = std::cos(a), sn = std::sin(a);
        m.vertex({r * c, r * sn, z0}, {s * c, s * sn, 0});
        m.vertex({r * c, r * sn, z1}, {s * c, s * sn, 0});
    }
    for (int k = 0; k < seg; ++k) {
        const unsigned i = base + 2u * static_cast<unsigned>(k);
        m.idx.insert(m.idx.end(), {i, i + 2, i + 1, i + 1, i + 2, i + 3});
    }
    if (!caps) return;
    for (int e = 0; e < 2; ++e) {
        const double z = e ? z1 : z0, nz = e ? 1.0 : -1.0;
        const unsigned c0 = m.count();
        m.vertex({0, 0, z}, {0, 0, nz});
        for (int k = 0; k <= seg; ++k) {
            const double a = 2 * kPi * k / seg;
            m.vertex({r * std::cos(a), r * std::sin(a), z}, {0, 0, nz});
        }
        for (int k = 0; k < seg; ++k) {
            const unsigned a = c0 + 1 + static_cast<unsigned>(k);
            if (e) m.idx.insert(m.idx.end(), {c0, a, a + 1});
            else m.idx.insert(m.idx.end(), {c0, a + 1, a});
        }
    }
}

void box(Mesh &m, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
{
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = side ? 1.0 : -1.0;
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            const unsigned b = m.count();
            for (int q = 0; q < 4; ++q) {
                Eigen::Vector3d p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[a1] = (q == 1 || q == 2) ? hi[a1] : lo[a1];
                p[a2] = (q >= 2) ? hi[a2] : lo[a2];
                m.vertex(p, n);
            }
            if (side) m.idx.insert(m.idx.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
            else m.idx.insert(m.idx.end(), {b, b + 2, b + 1, b, b + 3, b + 2});
        }
    }
}

// Column-major 4x4 of a pose.
void pose_matrix(const robot::Pose &T, double out[16])
{
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) out[c * 4 + r] = T.R(r, c);
    out[3] = out[7] = out[11] = 0;
    out[12] = T.p.x();
    out[13] = T.p.y();
    out[14] = T.p.z();
    out[15] = 1;
}

// Pose whose z axis runs from a to b (origin at a); the length comes back.
robot::Pose segment_pose(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double &len)
{
    robot::Pose T;
    T.p = a;
    const Eigen::Vector3d d = b - a;
    len = d.norm();
    if (len < 1e-9) return T;
    const Eigen::Vector3d z = d / len;
    const Eigen::Vector3d h = std::fabs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d x = h.cross(z).normalized();
    T.R.col(0) = x;
    T.R.col(1) = z.cross(x);
    T.R.col(2) = z;
    return T;
}

// Axis pose: z along the given frame's z, centred at its origin.
void set_colour(float r, float g, float b, float a = 1.0f)
{
    const GLfloat c[4] = {r, g, b, a};
    glColor4fv(c);
}

}  // namespace

struct Renderer::Impl {
    OSMesaContext ctx = nullptr;
    long clamped = 0;  // liquid surface vertices clamped in the current frame
    std::vector<unsigned char> buffer;  // the OSMesa colour buffer (RGBA)
    int width = 0, height = 0;
    struct Target {
        int samples = 1;
        GLuint fbo = 0, colour_rb = 0, depth_rb = 0;
    };
    std::vector<Target> targets;  // multisampled framebuffers of the current size
    int samples = 1, max_samples = 1;  // of the frame being drawn; the driver's limit
    GLuint fbo = 0;
    struct LiquidMesh {
        int sectors = 0, rings = 0;
        Mesh mesh;
        std::vector<double> cos_t, sin_t;
    };
    LiquidMesh meshes[2];  // world view, container view
    Mesh scratch;
    RenderColours colours;

    void make_current(int w, int h, int want_samples)
    {
        if (w != width || h != height) {
            if (!targets.empty() && OSMesaGetCurrentContext() == ctx) {
                for (Target &t : targets) {
                    glDeleteFramebuffers(1, &t.fbo);
                    glDeleteRenderbuffers(1, &t.colour_rb);
                    glDeleteRenderbuffers(1, &t.depth_rb);
                }
            }
            targets.clear();
            buffer.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 0);
            width = w;
            height = h;
        }
        if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
            throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
        samples = std::max(1, std::min(want_samples, max_samples));
        fbo = 0;
        if (samples > 1) {
            for (const Target &t : targets)
                if (t.samples == samples) fbo = t.fbo;
            if (fbo == 0) {
                Target t;
                t.samples = samples;
                glGenFramebuffers(1, &t.fbo);
                glGenRenderbuffers(1, &t.colour_rb);
                glGenRenderbuffers(1, &t.depth_rb);
                glBindRenderbuffer(GL_RENDERBUFFER, t.colour_rb);
                glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
                glBindRenderbuffer(GL_RENDERBUFFER, t.depth_rb);
                glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
                glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
                glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour_rb);
                glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_rb);
                if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
                    throw std::runtime_error("renderer: multisampled framebuffer incomplete");
                targets.push_back(t);
                fbo = t.fbo;
            }
        }
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    }

    void begin(const CameraConfig &cam, const float bg[3], int want_samples)
    {
        make_current(cam.width, cam.height, want_samples);
        glViewport(0, 0, cam.width, cam.height);
        glClearColor(bg[0], bg[1], bg[2], 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glDisable(GL_CULL_FACE);
        glEnable(GL_NORMALIZE);
        if (samples > 1) glEnable(GL_MULTISAMPLE);

        // Projection from the intrinsics (eye frame: x right, y up, -z forward).
        const double W = cam.width, H = cam.height, n = cam.near_m, f = cam.far_m;
        const double P[16] = {2 * cam.fx / W, 0, 0, 0,
                              0, 2 * cam.fy / H, 0, 0,
                              1 - 2 * cam.cx / W, 2 * cam.cy / H - 1, -(f + n) / (f - n), -1,
                              0, 0, -2 * f * n / (f - n), 0};
        glMatrixMode(GL_PROJECTION);
        glLoadMatrixd(P);
        // View: eye = diag(1, -1, -1) R^T (p - c).
        const Eigen::Matrix3d R = camera_rotation(cam);
        Eigen::Matrix3d V = R.transpose();
        V.row(1) *= -1;
        V.row(2) *= -1;
        const Eigen::Vector3d t = -V * cam.position;
        double M[16];
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) M[c * 4 + r] = V(r, c);
        M[3] = M[7] = M[11] = 0;
        M[12] = t.x();
        M[13] = t.y();
        M[14] = t.z();
        M[15] = 1;
        glMatrixMode(GL_MODELVIEW);
        glLoadMatrixd(M);

        // A directional light fixed in the parent frame, soft ambient.
        glEnable(GL_LIGHTING);
        glEnable(GL_LIGHT0);
        const GLfloat dir[4] = {0.35f, -0.55f, 0.76f, 0.0f};
        const GLfloat diffuse[4] = {0.65f, 0.65f, 0.65f, 1.0f}, ambient[4] = {0.40f, 0.40f, 0.40f, 1.0f};
        const GLfloat black[4] = {0, 0, 0, 1};
        glLightfv(GL_LIGHT0, GL_POSITION, dir);
        glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
        glLightfv(GL_LIGHT0, GL_AMBIENT, black);
        glLightfv(GL_LIGHT0, GL_SPECULAR, black);
        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
        glEnable(GL_COLOR_MATERIAL);
        glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    }

    Image finish()
    {
        if (samples > 1) {
            glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
        }
        std::vector<unsigned char> rgba(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        glFinish();
        Image img(width, height);
        for (int row = 0; row < height; ++row) {
            const unsigned char *src = &rgba[static_cast<size_t>(height - 1 - row) * static_cast<size_t>(width) * 4];
            unsigned char *dst = img.at(0, row);
            for (int c = 0; c < width; ++c) {
                dst[3 * c] = src[4 * c];
                dst[3 * c + 1] = src[4 * c + 1];
                dst[3 * c + 2] = src[4 * c + 2];
            }
        }
        return img;
    }

    void draw_at(const robot::Pose &T, const Mesh &m)
    {
        double M[16];
        pose_matrix(T, M);
        glPushMatrix();
        glMultMatrixd(M);
        draw(m);
        glPopMatrix();
    }

    // The liquid body in the container frame: top surface on the polar mesh,
    // side wall down to the base. Surface points above the rim `top` or below
    // the base are clamped to it and counted in `clamped`.
    const Mesh &build_liquid(LiquidMesh &lm, const LiquidSurface &s, int sectors, int rings, double top)
    {
        const double R = s.radius, h = s.fill_height;
        Mesh &liquid = lm.mesh;
        std::vector<double> &cos_t = lm.cos_t, &sin_t = lm.sin_t;
        if (sectors != lm.sectors || rings != lm.rings) {
            lm.sectors = sectors;
            lm.rings = rings;
            cos_t.resize(static_cast<size_t>(sectors));
            sin_t.resize(static_cast<size_t>(sectors));
            for (int k = 0; k < sectors; ++k) {
                const double a = 2 * kPi * k / sectors;
                cos_t[static_cast<size_t>(k)] = std::cos(a);
                sin_t[static_cast<size_t>(k)] = std::sin(a);
            }
            // Exact values at the quarter points (theta = 0, pi/2, pi, 3 pi/2).
            for (int q = 0; q < 4 && sectors % 4 == 0; ++q) {
                const size_t k = static_cast<size_t>(q * sectors / 4);
                cos_t[k] = q == 0 ? 1 : q == 2 ? -1 : 0;
                sin_t[k] = q == 1 ? 1 : q == 3 ? -1 : 0;
            }
            liquid.idx.clear();
            const unsigned S = static_cast<unsigned>(sectors);
            // Vertex 0: centre; ring j (1..rings) sector k: 1 + (j-1) S + k.
            for (unsigned k = 0; k < S; ++k) liquid.idx.insert(liquid.idx.end(), {0u, 1 + k, 1 + (k + 1) % S});
            for (unsigned j = 1; j < static_cast<unsigned>(rings); ++j)
                for (unsigned k = 0; k < S; ++k) {
                    const unsigned a = 1 + (j - 1) * S + k, b = 1 + (j - 1) * S + (k + 1) % S;
                    const unsigned c = a + S, d = b + S;
                    liquid.idx.insert(liquid.idx.end(), {a, c, d, a, d, b});
                }
            // Side: top ring copy (radial normals) and bottom ring.
            const unsigned side = 1 + static_cast<unsigned>(rings) * S;
            for (unsigned k = 0; k < S; ++k) {
                const unsigned t0 = side + k, t1 = side + (k + 1) % S, b0 = side + S + k, b1 = side + S + (k + 1) % S;
                liquid.idx.insert(liquid.idx.end(), {b0, b1, t1, b0, t1, t0});
            }
        }
        liquid.v.clear();
        // Per mode: wall terms a_n cos + b_n sin, radial profile and slope per ring.
        const int N = s.modes;
        std::vector<double> a(static_cast<size_t>(N)), b(static_cast<size_t>(N));
        std::vector<double> P(static_cast<size_t>(N * (rings + 1))), dP(static_cast<size_t>(N * (rings + 1)));
        for (int n = 0; n < N; ++n) {
            const SurfaceMode &m = s.mode[static_cast<size_t>(n)];
            a[static_cast<size_t>(n)] = m.amplitude * std::cos(m.direction);
            b[static_cast<size_t>(n)] = m.amplitude * std::sin(m.direction);
            for (int j = 0; j <= rings; ++j) {
                const double u = static_cast<double>(j) / rings;
                P[static_cast<size_t>(n * (rings + 1) + j)] = j == rings ? 1.0 : mode_profile(m.xi, u);
                dP[static_cast<size_t>(n * (rings + 1) + j)] = mode_profile_slope(m.xi, u) / R;
            }
        }
        const double w2g = s.spin * s.spin / (2 * s.gravity);
        auto point = [&](int j, int k, Eigen::Vector3d &p, Eigen::Vector3d &nrm) {
            const double r = R * j / rings, c = cos_t[static_cast<size_t>(k)], sn = sin_t[static_cast<size_t>(k)];
            double e = w2g * (r * r - 0.5 * R * R), er = 2 * w2g * r, et = 0;  // et: (1/r) d/dtheta, times r below
            for (int n = 0; n < N; ++n) {
                const double an = a[static_cast<size_t>(n)], bn = b[static_cast<size_t>(n)];
                const double pj = P[static_cast<size_t>(n * (rings + 1) + j)], dpj = dP[static_cast<size_t>(n * (rings + 1) + j)];
                e += pj * (an * c + bn * sn);
                er += dpj * (an * c + bn * sn);
                et += pj * (-an * sn + bn * c);
            }
            p = Eigen::Vector3d(r * c, r * sn, h + e);
            if (!(p.z() >= 0 && p.z() <= top)) {
                p.z() = std::clamp(p.z(), 0.0, top);
                ++clamped;
            }
            // grad = er e_r + (et / r) e_theta; near the centre the profile is
            // linear in r, so et / r -> the slope at 0.
            double gt;
            if (j == 0) {
                gt = 0;
                double gx = 0, gy = 0;
                for (int n = 0; n < N; ++n) {
                    gx += dP[static_cast<size_t>(n * (rings + 1))] * a[static_cast<size_t>(n)];
                    gy += dP[static_cast<size_t>(n * (rings + 1))] * b[static_cast<size_t>(n)];
                }
                nrm = Eigen::Vector3d(-gx, -gy, 1).normalized();
                return;
            }
            gt = et / r;
            const double gx = er * c - gt * sn, gy = er * sn + gt * c;
            nrm = Eigen::Vector3d(-gx, -gy, 1).normalized();
        };
        Eigen::Vector3d p, nrm;
        point(0, 0, p, nrm);
        liquid.vertex(p, nrm);
        for (int j = 1; j <= rings; ++j)
            for (int k = 0; k < sectors; ++k) {
                point(j, k, p, nrm);
                liquid.vertex(p, nrm);
            }
        const size_t wall0 = 6 * (1 + static_cast<size_t>(rings - 1) * static_cast<size_t>(sectors));
        for (int k = 0; k < sectors; ++k) {
            const float *w = &liquid.v[wall0 + 6 * static_cast<size_t>(k)];
            liquid.vertex(Eigen::Vector3d(w[0], w[1], w[2]), Eigen::Vector3d(cos_t[static_cast<size_t>(k)], sin_t[static_cast<size_t>(k)], 0));
        }
        for (int k = 0; k < sectors; ++k)
            liquid.vertex(Eigen::Vector3d(R * cos_t[static_cast<size_t>(k)], R * sin_t[static_cast<size_t>(k)], 0),
                          Eigen::Vector3d(cos_t[static_cast<size_t>(k)], sin_t[static_cast<size_t>(k)], 0));
        return liquid;
    }

    // Opaque parts of a container (base, liquid) in its frame.
    void container_opaque(const ContainerView &c, int view, int sectors, int rings)
    {
        const double R = c.surface.radius, Ro = R + c.wall_thickness;
        scratch.clear();
        cylinder(scratch, Ro, -0.006, 0.0, 64, true);
        set_colour(0.70f, 0.72f, 0.75f);
        draw_at(c.pose, scratch);
        const Mesh &liquid = build_liquid(meshes[view], c.surface, sectors, rings, c.wall_height);
        set_colour(colours.liquid[0], colours.liquid[1], colours.liquid[2]);
        // The container camera sees the dyed liquid against the light: one
        // flat colour (what the measurement segments), lit in the world view.
        if (view == 1) glDisable(GL_LIGHTING);
        draw_at(c.pose, liquid);
        if (view == 1) glEnable(GL_LIGHTING);
    }

    // The glass wall: back faces, then front faces, blended, no depth writes.
    void container_glass(const ContainerView &c)
    {
        const double Ro = c.surface.radius + c.wall_thickness;
        scratch.clear();
        cylinder(scratch, Ro, 0.0, c.wall_height, 128, false);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glDepthMask(GL_FALSE);
        glEnable(GL_CULL_FACE);
        set_colour(colours.glass[0], colours.glass[1], colours.glass[2], colours.glass[3]);
        for (GLenum face : {GL_FRONT, GL_BACK}) {
            glCullFace(face);
            draw_at(c.pose, scratch);
        }
        glDisable(GL_CULL_FACE);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    }
};

Renderer::Renderer(const RenderOptions &opt) : opt_(opt), impl_(std::make_unique<Impl>())
{
    if (opt.sectors < 16 || opt.sectors > 4096 || opt.sectors % 4 != 0)
        throw std::invalid_argument("renderer: sectors must be a multiple of 4 in 16..4096");
    if (opt.rings < 2 || opt.rings > 1024) throw std::invalid_argument("renderer: rings must be in 2..1024");
    if (opt.world_sectors < 16 || opt.world_sectors > 4096 || opt.world_sectors % 4 != 0)
        throw std::invalid_argument("renderer: world_sectors must be a multiple of 4 in 16..4096");
    if (opt.world_rings < 2 || opt.world_rings > 1024) throw std::invalid_argument("renderer: world_rings must be in 2..1024");
    if (opt.samples < 1 || opt.samples > 16 || opt.world_samples < 1 || opt.world_samples > 16)
        throw std::invalid_argument("renderer: samples must be in 1..16");
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->ctx == nullptr) throw std::runtime_error("renderer: OSMesa context creation failed");
    impl_->make_current(64, 64, 1);
    GLint ms = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &ms);
    impl_->max_samples = ms > 0 ? ms : 1;
}

Renderer::~Renderer()
{
    if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

int Renderer::samples() const { return std::min(opt_.samples, impl_->max_samples); }

long Renderer::clamped_vertices() const { return impl_->clamped; }

std::string Renderer::gl_description() const
{
    impl_->make_current(impl_->width > 0 ? impl_->width : 64, impl_->height > 0 ? impl_->height : 64, 1);
    const char *r = reinterpret_cast<const char *>(glGetString(GL_RENDERER));
    const char *v = reinterpret_cast<const char *>(glGetString(GL_VERSION));
    return std::string(r ? r : "?") + ", GL " + (v ? v : "?");
}

Image Renderer::world(const SceneState &s, const CameraConfig &cam)
{
    std::string why = camera_problem(cam);
    if (!why.empty()) throw std::invalid_argument("renderer: bad camera: " + why);
    why = scene_problem(s);
    if (!why.empty()) throw std::invalid_argument("renderer: bad scene: " + why);
    const float sky[3] = {0.93f, 0.94f, 0.96f};
    impl_->begin(cam, sky, opt_.world_samples);
    impl_->clamped = 0;
    Mesh &m = impl_->scratch;

    // Floor (z = 0) as a light square with a darker border.
    m.clear();
    box(m, {-1.0, -1.5, -0.02}, {2.5, 1.5, 0.0});
    set_colour(0.78f, 0.78f, 0.76f);
    draw(m);

    if (s.arm) {
        static const robot::SmartSix arm = robot::SmartSix::standard();
        const auto T = dh_frames(arm, s.q);
        // Pedestal under the first joint.
        m.clear();
        cylinder(m, 0.22, 0.0, 0.18, 48, true);
        set_colour(0.25f, 0.25f, 0.28f);
        draw(m);
        const double radius[6] = {0.16, 0.10, 0.09, 0.075, 0.06, 0.045};
        for (int i = 0; i < 6; ++i) {
            // Link: from this joint's frame to the next one's (the DH offsets).
            const Eigen::Vector3d a = T[static_cast<size_t>(i)].p, b = T[static_cast<size_t>(i) + 1].p;
            double len = 0;
            const robot::Pose L = segment_pose(a, b, len);
            if (len > 1e-6) {
                m.clear();
                cylinder(m, radius[i] * 0.8, 0.0, len, 32, true);
                set_colour(0.92f, 0.45f, 0.10f);
                impl_->draw_at(L, m);
            }
            // Joint housing along the joint axis (z of frame i).
            m.clear();
            cylinder(m, radius[i], -radius[i], radius[i], 32, true);
            set_colour(0.30f, 0.30f, 0.33f);
            impl_->draw_at(T[static_cast<size_t>(i)], m);
        }
        // Flange to tray.
        double len = 0;
        const robot::Pose L = segment_pose(T[6].p, s.tray.p, len);
        if (len > 1e-6) {
            m.clear();
            cylinder(m, 0.03, 0.0, len, 24, true);
            set_colour(0.55f, 0.55f, 0.58f);
            impl_->draw_at(L, m);
        }
    }

    // Tray: a plate whose top face is the tray origin's plane, covering the containers.
    double xmin = -0.5 * s.tray_size[0], xmax = 0.5 * s.tray_size[0];
    double ymin = -0.5 * s.tray_size[1], ymax = 0.5 * s.tray_size[1];
    for (const ContainerView &c : s.containers) {
        const Eigen::Vector3d o = s.tray.R.transpose() * (c.pose.p - s.tray.p);
        const double r = c.surface.radius + c.wall_thickness + 0.02;
        xmin = std::min(xmin, o.x() - r);
        xmax = std::max(xmax, o.x() + r);
        ymin = std::min(ymin, o.y() - r);
        ymax = std::max(ymax, o.y() + r);
    }
    m.clear();
    box(m, {xmin, ymin, -s.tray_size[2]}, {xmax, ymax, 0.0});
    set_colour(0.35f, 0.37f, 0.40f);
    impl_->draw_at(s.tray, m);

    for (const ContainerView &c : s.containers) impl_->container_opaque(c, 0, opt_.world_sectors, opt_.world_rings);
    for (const ContainerView &c : s.containers) impl_->container_glass(c);
    return impl_->finish();
}

Image Renderer::container(const SceneState &s, size_t i, const CameraConfig &cam)
{
    std::string why = camera_problem(cam);
    if (!why.empty()) throw std::invalid_argument("renderer: bad camera: " + why);
    why = scene_problem(s);
    if (!why.empty()) throw std::invalid_argument("renderer: bad scene: " + why);
    if (i >= s.containers.size()) throw std::invalid_argument("renderer: no container " + std::to_string(i + 1));
    impl_->begin(cam, impl_->colours.background, opt_.samples);
    impl_->clamped = 0;
    ContainerView c = s.containers[i];
    c.pose = robot::Pose{};  // the camera is in the container frame
    impl_->container_opaque(c, 1, opt_.sectors, opt_.rings);
    impl_->container_glass(c);
    return impl_->finish();
}

}  // namespace slosh::sim
