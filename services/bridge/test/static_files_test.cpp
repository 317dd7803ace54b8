// The bridge's static file rules (static_files.hpp) on a real directory tree with real symlinks:
// what is inside the root is served with its type, nothing outside it is, however asked for.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "bolter/testing/temp_dir.hpp"
#include "static_files.hpp"

namespace fs = std::filesystem;
using bolter::bridge::StaticSite;
using testing::HasSubstr;

namespace {

using bolter::testing::TempDir;

// root/ holds the site; secret.txt beside it is what a traversal would reach.
struct Site : testing::Test {
  TempDir t;
  StaticSite site;
  void SetUp() override {
    site.root = t.path / "root";
    t.write("root/index.html", "<h1>hmi</h1>");
    t.write("root/hmi.js", "let x = 1;");
    t.write("root/hmi.css", "body{}");
    t.write("root/img/logo.png", "\x89PNG");
    t.write("root/sub/index.html", "sub index");
    t.write("root/data.bin", "raw");
    t.write("secret.txt", "secret");
    t.write("outside/index.html", "outside");
    fs::create_symlink(t.path / "secret.txt", site.root / "leak.txt");
    fs::create_symlink(t.path / "outside", site.root / "out");
    fs::create_symlink(site.root / "hmi.js", site.root / "alias.js");  // inside: fine
    site.generated["/config.json"] = R"({"poses":[]})";
  }
};

TEST_F(Site, RootAndItsQueryServeIndexHtmlAsHtml) {
  for (const char* target : {"/", "/?token=abcdefghijklmnop", "/index.html", "/#x"}) {
    const auto r = site.get("GET", target);
    EXPECT_EQ(r.status, 200) << target;
    EXPECT_EQ(r.body, "<h1>hmi</h1>") << target;
    EXPECT_EQ(r.content_type, "text/html; charset=utf-8") << target;
  }
  EXPECT_EQ(site.get("GET", "/sub/").body, "sub index");
}

TEST_F(Site, ContentTypeFollowsTheExtension) {
  EXPECT_EQ(site.get("GET", "/hmi.js").content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(site.get("GET", "/hmi.css").content_type, "text/css; charset=utf-8");
  EXPECT_EQ(site.get("GET", "/img/logo.png").content_type, "image/png");
  EXPECT_EQ(site.get("GET", "/data.bin").content_type, "application/octet-stream");
  const auto c = site.get("GET", "/config.json");
  EXPECT_EQ(c.status, 200);
  EXPECT_EQ(c.content_type, "application/json");
  EXPECT_EQ(c.body, R"({"poses":[]})");
}

TEST_F(Site, DotDotInAnySpellingIsRefused) {
  for (const char* target :
       {"/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt",
        "/sub/%2e%2e/%2e%2e/secret.txt", "/./index.html", "/..", "/sub/.."}) {
    const auto r = site.get("GET", target);
    EXPECT_EQ(r.status, 400) << target;
    EXPECT_THAT(r.body, HasSubstr("segments")) << target;
    EXPECT_THAT(r.body, testing::Not(HasSubstr("secret"))) << target;
  }
}

TEST_F(Site, AbsoluteFormsBackslashesNulAndBadEscapesAreRefused) {
  for (const char* target : {"http://localhost/index.html", "index.html", "", "*"})
    EXPECT_EQ(site.get("GET", target).status, 400) << target;
  const auto abs = site.get("GET", (t.path / "secret.txt").string().substr(1));
  EXPECT_EQ(abs.status, 400);
  for (const char* target :
       {"/..\\secret.txt", "/%5c..%5csecret.txt", "/index.html%00.js", "/%zz", "/%4", "/%"})
    EXPECT_EQ(site.get("GET", target).status, 400) << target;
}

TEST_F(Site, AnAbsolutePathIsLookedUpInsideTheRoot) {
  // "//etc/passwd" and "/" + an absolute path name files under the root, which do not exist.
  EXPECT_EQ(site.get("GET", "//etc/passwd").status, 404);
  EXPECT_EQ(site.get("GET", "/" + (t.path / "secret.txt").string()).status, 404);
}

TEST_F(Site, SymlinksOutOfTheRootAreNotFound) {
  for (const char* target : {"/leak.txt", "/out/index.html", "/out/"}) {
    const auto r = site.get("GET", target);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_THAT(r.body, testing::Not(HasSubstr("secret"))) << target;
    EXPECT_THAT(r.body, testing::Not(HasSubstr("outside"))) << target;
  }
  const auto inside = site.get("GET", "/alias.js");
  EXPECT_EQ(inside.status, 200);
  EXPECT_EQ(inside.body, "let x = 1;");
}

TEST_F(Site, ARootThatIsItselfASymlinkStillServesItsFiles) {
  fs::create_symlink(site.root, t.path / "link-root");
  site.root = t.path / "link-root";
  EXPECT_EQ(site.get("GET", "/hmi.js").status, 200);
  EXPECT_EQ(site.get("GET", "/leak.txt").status, 404);
}

TEST_F(Site, MissingFilesAndDirectoriesAre404) {
  EXPECT_EQ(site.get("GET", "/nope.html").status, 404);
  EXPECT_EQ(site.get("GET", "/img").status, 404);   // a directory, not a file
  EXPECT_EQ(site.get("GET", "/img/").status, 404);  // no index.html in it
  EXPECT_THAT(site.get("GET", "/nope.html").body, HasSubstr("/nope.html: not found"));
}

TEST_F(Site, OnlyGetAndHead) {
  EXPECT_EQ(site.get("HEAD", "/").status, 200);
  const auto post = site.get("POST", "/");
  EXPECT_EQ(post.status, 405);
  EXPECT_THAT(post.body, HasSubstr("POST is not served"));
  EXPECT_EQ(site.get("DELETE", "/index.html").status, 405);
}

TEST(StaticSite, NoRootServesOnlyTheGeneratedDocuments) {
  StaticSite site;
  site.generated["/config.json"] = "{}";
  EXPECT_EQ(site.get("GET", "/config.json").status, 200);
  const auto r = site.get("GET", "/");
  EXPECT_EQ(r.status, 404);
  EXPECT_THAT(r.body, HasSubstr("no web HMI installed"));
}

}  // namespace
