// RenderTarget (render/render_target.h): a sampleable colour texture for views shown as images,
// and resize() that keeps the target while its size and options stay the same.
#include <doctest/doctest.h>

#include "render/context.h"
#include "render/gl_api.h"
#include "render/render_target.h"

using namespace mar;
using namespace mar::render;

TEST_CASE("render target: texture colour, resize keeps or recreates, readback") {
    auto ctx = createOSMesaContext();
    if (!ctx) {
        MESSAGE("OSMesa unavailable here: " << ctx.message());
        return;
    }
    using Color = RenderTarget::Color;
    RenderTarget t;
    CHECK(t.colorTexture() == 0);
    REQUIRE(t.resize(64, 32, 0, Color::Texture));
    CHECK(t.width() == 64);
    CHECK(t.height() == 32);
    const unsigned tex = t.colorTexture();
    REQUIRE(tex != 0);
    // Drawn into and read back through the texture attachment.
    t.bind();
    gl::ClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    gl::Clear(GL_COLOR_BUFFER_BIT);
    Image img = t.read();
    REQUIRE(img.width == 64);
    CHECK(img.rgba[0] == 255);
    CHECK(img.rgba[1] == 0);
    CHECK(img.rgba[static_cast<size_t>(64 * 32 - 1) * 4] == 255);

    // Same size and options: the same target, its contents kept.
    REQUIRE(t.resize(64, 32, 0, Color::Texture));
    CHECK(t.colorTexture() == tex);
    CHECK(t.read().rgba[0] == 255);
    // Another size: recreated at that size, still a texture.
    REQUIRE(t.resize(40, 50, 0, Color::Texture));
    CHECK(t.width() == 40);
    CHECK(t.height() == 50);
    CHECK(t.colorTexture() != 0);
    // Other options: a renderbuffer target, no texture.
    REQUIRE(t.resize(40, 50));
    CHECK(t.colorTexture() == 0);
    CHECK(t.read().width == 40);
    // Texture targets are single-sample: asking for MSAA still gives a texture.
    REQUIRE(t.create(16, 16, 4, Color::Texture));
    CHECK(t.colorTexture() != 0);
    CHECK_FALSE(t.resize(0, 16, 0, Color::Texture));
    t.destroy();
    CHECK(t.colorTexture() == 0);
}
