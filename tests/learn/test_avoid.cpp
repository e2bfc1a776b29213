// The avoid data and model: the shipped models/avoid-sim.j48 comes out of the documented
// command byte for byte; avoid_train's ARFF (thesis attribute names, class collision {0,1}) is
// deterministic and j48 grows the same tree from it; a directory of labelled frames gives the same
// instances as the frames measured directly.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "firmware/config.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/world.hpp"
#include "tests/learn/learn_util.hpp"
#include "tools/learn/avoid_data.hpp"
#include "tools/learn/c45.hpp"
#include "tools/learn/folds.hpp"
#include "vision/pipeline.hpp"

using learn_test::read_text;
using learn_test::run;
using learn_test::tool;

namespace {

std::string temp_dir() {
    char name[] = "/tmp/learn-avoid-XXXXXX";
    return mkdtemp(name) ? name : "/tmp";
}

// The documented command of docs/learning.md and docs/experiments.md.
const char* kShippedArgs = "--config config/soccer.ini --paths 1000 --seed 1 --collide-cm 22 --step-cm 2.4 -M 5";

}  // namespace

TEST(AvoidModel, ShippedSimModelComesOutOfTheDocumentedCommand) {
    const std::string dir = temp_dir();
    const learn_test::Outcome o = run(tool("avoid_train") + " " + kShippedArgs + " --out " + dir + "/m.j48");
    ASSERT_EQ(o.status, 0) << o.out;
    const std::string made = read_text(dir + "/m.j48");
    const std::string shipped = read_text("models/avoid-sim.j48");
    ASSERT_FALSE(shipped.empty());
    EXPECT_EQ(made, shipped);
    std::remove((dir + "/m.j48").c_str());
    rmdir(dir.c_str());
}

TEST(AvoidModel, ArffIsDeterministicAndJ48GrowsTheSameTreeFromIt) {
    const std::string dir = temp_dir();
    const std::string args = " --paths 60 --seed 3 -M 5 --no-progress";
    ASSERT_EQ(run(tool("avoid_train") + args + " --arff " + dir + "/a.arff --out " + dir + "/m.j48").status, 0);
    ASSERT_EQ(run(tool("avoid_train") + args + " --arff " + dir + "/b.arff --out " + dir + "/n.j48").status, 0);
    const std::string arff = read_text(dir + "/a.arff");
    EXPECT_EQ(arff, read_text(dir + "/b.arff"));
    EXPECT_EQ(read_text(dir + "/m.j48"), read_text(dir + "/n.j48"));
    EXPECT_EQ(arff.rfind("@relation avoid-sim\n\n@attribute dRoundness numeric\n@attribute dCompactness numeric\n", 0), 0u);
    EXPECT_NE(arff.find("@attribute dicRadius numeric\n@attribute collision {0,1}\n\n@data\n"), std::string::npos);
    learn::Dataset d = learn_test::load(dir + "/a.arff");
    ASSERT_GT(d.rows(), 500u);
    learn::J48Options o;
    o.min_instances = 5;
    learn::J48 tree(o);
    tree.train(d, learn::all_rows(d));
    EXPECT_NE(read_text(dir + "/m.j48").find("\n\n" + tree.text()), std::string::npos);
    const learn_test::Outcome j = run(tool("j48") + " -t " + dir + "/a.arff -M 5 -no-cv");
    EXPECT_NE(j.out.find(tree.text()), std::string::npos);
    for (const char* f : {"a.arff", "b.arff", "m.j48", "n.j48"}) std::remove((dir + "/" + f).c_str());
    rmdir(dir.c_str());
}

TEST(AvoidFrames, LabelledFramesDirectoryGivesTheInstancesOfTheFrames) {
    fw::Config cfg;
    std::string err;
    ASSERT_TRUE(fw::load_config("config/soccer.ini", cfg, err)) << err;
    cfg.apply_camera_model();
    auto world = std::make_unique<hal::sim::World>(cfg.sim.world);
    auto cam = std::make_unique<hal::sim::SimCamera>(*world, cfg.sim.camera);
    auto pipe = std::make_unique<vision::Pipeline>();
    ASSERT_TRUE(pipe->init(cfg.vision));
    auto frame = std::make_unique<hal::CameraFrame>();
    const std::string dir = temp_dir();
    std::string labels = "frame,collision\n";
    learn::Dataset direct = learn::avoid_dataset("direct");
    int with_line = 0;
    for (int i = 0; i < 12; ++i) {
        hal::sim::SceneState s;
        s.robot = hal::sim::Pose2{-60.0 + 10 * i, 20.0 - 3 * i, 0.3 * i};
        s.ball_x_cm = 200;  // off the field
        cam->render_scene(s, i, i * 58824, *frame, nullptr);
        const vision::CaptureImage& img = frame->image;
        cv::Mat bgr(img.height, img.width, CV_8UC3);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(img.at(x, y).b, img.at(x, y).g, img.at(x, y).r);
        const std::string name = "f" + std::to_string(i) + ".png";
        ASSERT_TRUE(cv::imwrite(dir + "/" + name, bgr));
        labels += name + "," + std::to_string(i % 2) + "\n";
        vision::Percept p;
        pipe->process(vision::view(img), i, p);
        if (p.line_seen) {
            learn::add_avoid_instance(direct, p.line_features, i % 2);
            ++with_line;
        }
    }
    ASSERT_GT(with_line, 2);
    { std::ofstream(dir + "/labels.csv") << labels; }
    std::unique_ptr<learn::FrameSource> src = learn::open_frames_directory(dir, err);
    ASSERT_TRUE(src) << err;
    learn::Dataset from_dir = learn::avoid_dataset("frames");
    learn::AvoidCounts n;
    ASSERT_TRUE(learn::collect_avoid_frames(*src, cfg.vision, from_dir, n, err)) << err;
    EXPECT_EQ(n.frames, 12);
    EXPECT_EQ(from_dir.values, direct.values);
    // The same directory through the tool: the ARFF of exactly these instances.
    ASSERT_EQ(run(tool("avoid_train") + " --frames " + dir + " --arff " + dir + "/f.arff --out " + dir + "/f.j48").status, 0);
    const learn::Dataset arff = learn_test::load(dir + "/f.arff");
    EXPECT_EQ(arff.values, direct.values);
    // Errors name labels.csv and its line.
    { std::ofstream(dir + "/labels.csv") << "frame,collision\nf0.png,1\nf1.png,yes\n"; }
    src = learn::open_frames_directory(dir, err);
    learn::AvoidCounts n2;
    learn::Dataset bad = learn::avoid_dataset("bad");
    EXPECT_FALSE(learn::collect_avoid_frames(*src, cfg.vision, bad, n2, err));
    EXPECT_EQ(err, dir + "/labels.csv:3: label 'yes' is not 0 or 1");
    { std::ofstream(dir + "/labels.csv") << "file,label\n"; }
    const learn_test::Outcome o = run(tool("avoid_train") + " --frames " + dir);
    EXPECT_EQ(o.status, 2);
    EXPECT_NE(o.out.find(dir + "/labels.csv:1: header 'frame,collision' expected, got 'file,label'"), std::string::npos) << o.out;
    { std::ofstream(dir + "/labels.csv") << "frame,collision\nnothere.png,0\n"; }
    EXPECT_NE(run(tool("avoid_train") + " --frames " + dir).out.find("labels.csv:2: " + dir + "/nothere.png: cannot read as an image"),
              std::string::npos);
    std::system(("rm -rf " + dir).c_str());
}
