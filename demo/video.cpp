// SPDX-License-Identifier: MIT
#include "video.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace vorton::demo {

namespace {

std::string Extension(const std::string& path) {
    const std::size_t dot = path.rfind('.');
    return dot == std::string::npos ? "" : path.substr(dot + 1);
}

// Encoder arguments per container. yuv420p (what players expect of mp4/webm) needs even sizes.
std::vector<std::string> EncoderArgs(const std::string& ext) {
    if (ext == "mp4") return {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
                              "-movflags", "+faststart"};
    if (ext == "webm") return {"-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "34", "-deadline", "realtime",
                               "-cpu-used", "8", "-pix_fmt", "yuv420p"};
    // gif: one palette from all frames (palettegen waits for the end of the stream), no dithering noise.
    return {"-filter_complex", "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=bayer",
            "-loop", "0"};
}

}  // namespace

std::string FindProgram(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return "";
    std::string dirs = path;
    std::size_t start = 0;
    for (;;) {
        const std::size_t colon = dirs.find(':', start);
        std::string dir = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
        if (dir.empty()) dir = ".";
        const std::string candidate = dir + "/" + program;
        struct stat sb;
        if (::stat(candidate.c_str(), &sb) == 0 && S_ISREG(sb.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        if (colon == std::string::npos) return "";
        start = colon + 1;
    }
}

std::unique_ptr<VideoWriter> VideoWriter::Start(const std::string& path, int width, int height, const std::string& fps,
                                                Status* status) {
    auto fail = [&](const std::string& why) {
        *status = Status::Invalid("--video " + path + ": " + why);
        return nullptr;
    };
    const std::string ext = Extension(path);
    if (ext != "mp4" && ext != "webm" && ext != "gif") return fail("expected a file ending in .mp4, .webm or .gif");
    if (ext != "gif" && (width % 2 || height % 2))
        return fail(ext + " (yuv420p) needs an even width and height, --size is " + std::to_string(width) + "x" +
                    std::to_string(height));
    const std::string ffmpeg = FindProgram("ffmpeg");
    if (ffmpeg.empty())
        return fail("the program ffmpeg is not installed (not found on PATH); install it (Debian: apt-get install "
                    "ffmpeg) or write PNG frames with --frames DIR");
    {
        // Created here so an unwritable place fails before the first step (ffmpeg overwrites it: -y).
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) return fail(std::string("cannot create the file: ") + std::strerror(errno));
        ::close(fd);
    }
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return fail(std::string("cannot create a pipe: ") + std::strerror(errno));
    std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
                                     "-s", std::to_string(width) + "x" + std::to_string(height), "-framerate", fps,
                                     "-i", "pipe:0"};
    for (std::string& a : EncoderArgs(ext)) args.push_back(std::move(a));
    args.insert(args.end(), {"-y", path});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);  // the read end becomes ffmpeg's stdin
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
        ::close(fds[1]);
        ::unlink(path.c_str());
        return fail("cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    // A dead ffmpeg must show as a write error here, not kill the demo.
    std::signal(SIGPIPE, SIG_IGN);
    std::unique_ptr<VideoWriter> w(new VideoWriter());
    w->mPath = path;
    w->mWidth = width;
    w->mHeight = height;
    w->mFd = fds[1];
    w->mPid = pid;
    *status = {};
    return w;
}

Status VideoWriter::Write(const render::Image& frame) {
    if (mFd < 0) return {StatusCode::IoError, "--video " + mPath + ": ffmpeg is not running"};
    if (frame.width != mWidth || frame.height != mHeight)
        return {StatusCode::IoError, "--video " + mPath + ": frame size changed"};
    const std::uint8_t* p = frame.rgba.data();
    std::size_t left = frame.rgba.size();
    while (left > 0) {
        const ssize_t n = ::write(mFd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const std::string why = std::strerror(errno);
            Finish();
            return {StatusCode::IoError, "--video " + mPath + ": ffmpeg stopped reading frames (" + why + ")"};
        }
        p += n;
        left -= std::size_t(n);
    }
    ++mFrames;
    return {};
}

Status VideoWriter::Finish() {
    if (mPid < 0) return {};
    if (mFd >= 0) ::close(mFd);
    mFd = -1;
    int wstatus = 0;
    pid_t r;
    do r = ::waitpid(mPid, &wstatus, 0);
    while (r < 0 && errno == EINTR);
    mPid = -1;
    if (r < 0 || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
        return {StatusCode::IoError, "--video " + mPath + ": ffmpeg failed" +
                                         (r >= 0 && WIFEXITED(wstatus) ? " (exit " + std::to_string(WEXITSTATUS(wstatus)) + ")"
                                                                       : std::string()) +
                                         "; its message is above"};
    return {};
}

VideoWriter::~VideoWriter() { Finish(); }

}  // namespace vorton::demo
