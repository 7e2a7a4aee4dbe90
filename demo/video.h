// SPDX-License-Identifier: MIT
// --video: rendered frames piped to ffmpeg, run as a separate program (Debian package ffmpeg), as they are
// rendered, so no PNGs need to touch the disk. The container and codec follow the file's extension:
// .mp4 (H.264, yuv420p), .webm (VP9), .gif (one palette for the whole clip).
#pragma once

#include <memory>
#include <string>
#include <sys/types.h>

#include "render/image.h"
#include "vorton/status.h"

namespace vorton::demo {

/// Full path of `program` found on $PATH (as execvp would), or "" when there is none.
std::string FindProgram(const std::string& program);

class VideoWriter {
public:
    /// Checks everything that can be checked before the first step: the extension, even sizes for mp4 and
    /// webm, that ffmpeg is on $PATH (else an error naming the missing program), that FILE can be created;
    /// then starts ffmpeg reading width x height RGBA frames at `fps` (a number or a ratio "30/2").
    /// Nullptr and *status (InvalidArgument, naming --video and the file) on failure.
    static std::unique_ptr<VideoWriter> Start(const std::string& path, int width, int height, const std::string& fps,
                                              Status* status);
    /// Sends one frame (width x height, top row first). IoError when ffmpeg has gone away.
    Status Write(const render::Image& frame);
    /// Closes the pipe and waits for ffmpeg to finish the file; IoError if it failed. Called by the
    /// destructor when not called before (so a run that stops early still leaves a playable file).
    Status Finish();
    ~VideoWriter();
    int Frames() const { return mFrames; }
    const std::string& Path() const { return mPath; }

    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

private:
    VideoWriter() = default;
    std::string mPath;
    int mWidth = 0, mHeight = 0, mFrames = 0;
    int mFd = -1;
    pid_t mPid = -1;
};

}  // namespace vorton::demo
