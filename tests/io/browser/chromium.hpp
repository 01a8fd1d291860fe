#pragma once
// Headless Chromium driven over the DevTools protocol through a pipe (--remote-debugging-pipe:
// NUL-terminated JSON messages on the browser's file descriptors 3 and 4), for the replay
// page's browser test. Test-only: POSIX, one page, synchronous calls with a time limit. The
// browser is started in its own process group and ended by that group's id, never by name.

#include <deltaarray/io/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace replay_browser {

using deltaarray::io::Json;

/// One headless Chromium with one page (a tab) attached.
class Chromium {
 public:
  /// Starts @p executable headless with a viewport of @p width x @p height CSS pixels at a
  /// device scale factor of 1 and attaches to a blank page.
  /// @throws std::runtime_error if it cannot start or does not answer within the time limit.
  Chromium(const std::string& executable, int width, int height) {
    ::signal(SIGPIPE, SIG_IGN);  // a browser that died must fail a call, not end the test
    char pattern[] = "/tmp/deltaarray-chromium-XXXXXX";
    if (!::mkdtemp(pattern)) throw std::runtime_error("Chromium: cannot create a profile folder");
    profile_ = pattern;
    int toBrowser[2], fromBrowser[2];
    if (::pipe(toBrowser) != 0 || ::pipe(fromBrowser) != 0)
      throw std::runtime_error("Chromium: cannot create pipes");
    const std::string size =
        "--window-size=" + std::to_string(width) + "," + std::to_string(height);
    std::vector<std::string> args = {
        executable, "--headless",
        // The page is our own file; the sandbox, which guards
        // against hostile web content, cannot run as root.
        "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe", "--user-data-dir=" + profile_,
        "--no-first-run", "--no-default-browser-check", "--disable-extensions",
        "--disable-background-networking", "--disable-sync", "--disable-dev-shm-usage",
        "--mute-audio", "--hide-scrollbars", "--force-device-scale-factor=1", size, "about:blank"};
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("Chromium: fork failed");
    if (pid_ == 0) {  // the child: fds 3 and 4 are the protocol, output to a log
      ::setpgid(0, 0);
      const int in = ::fcntl(toBrowser[0], F_DUPFD, 10), out = ::fcntl(fromBrowser[1], F_DUPFD, 10);
      ::dup2(in, 3);
      ::dup2(out, 4);
      const int log =
          ::open((profile_ + "/chromium.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log >= 0) {
        ::dup2(log, 1);
        ::dup2(log, 2);
      }
      for (int fd = 5; fd < 1024; ++fd)
        ::close(fd);
      std::vector<char*> argv;
      for (std::string& a : args)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);  // also from here: no race with the child's own call
    ::close(toBrowser[0]);
    ::close(fromBrowser[1]);
    write_ = toBrowser[1];
    read_ = fromBrowser[0];
    Json created = callBrowser("Target.createTarget", object({{"url", Json("about:blank")}}));
    Json attach = object({{"targetId", created.at("targetId")}, {"flatten", Json(true)}});
    session_ = callBrowser("Target.attachToTarget", attach).at("sessionId").string();
    for (const char* domain : {"Page.enable", "Runtime.enable", "Network.enable", "Log.enable"})
      call(domain);
    Json metrics = object({{"width", Json(width)},
                           {"height", Json(height)},
                           {"deviceScaleFactor", Json(1)},
                           {"mobile", Json(false)}});
    call("Emulation.setDeviceMetricsOverride", metrics);
  }

  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  /// Closes the browser (Browser.close; after 5 s its process group is killed) and removes
  /// its profile folder.
  ~Chromium() {
    if (pid_ > 0) {
      try {
        timeoutMs_ = 3000;
        callBrowser("Browser.close");
      } catch (const std::exception&) {
      }
      ::close(write_);
      ::close(read_);
      if (!waitForExit(std::chrono::seconds(5))) {
        ::kill(-pid_, SIGKILL);
        int status = 0;
        ::waitpid(pid_, &status, 0);
      }
    }
    std::error_code ec;
    std::filesystem::remove_all(profile_, ec);
  }

  /// Builds an object from (key, value) pairs.
  static Json object(std::initializer_list<std::pair<const char*, Json>> members) {
    Json o = Json::object();
    for (const auto& [k, v] : members)
      o[k] = v;
    return o;
  }

  /// A protocol method on the page's session; its result.
  /// @throws std::runtime_error with the browser's message on an error or after the limit.
  Json call(const std::string& method, const Json& params = Json::object()) {
    return send(method, params, session_);
  }
  /// A protocol method of the browser itself (no session).
  Json callBrowser(const std::string& method, const Json& params = Json::object()) {
    return send(method, params, "");
  }

  /// Loads @p url and waits for its load event.
  void navigate(const std::string& url) {
    loaded_ = false;
    call("Page.navigate", object({{"url", Json(url)}}));
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs_);
    while (!loaded_) {
      if (std::chrono::steady_clock::now() > end)
        throw std::runtime_error("Chromium: " + url + " did not load in time");
      pump(50);
    }
  }

  /// The value of the JavaScript @p expression in the page (a promise is awaited); returned
  /// by value, so it must be JSON-serialisable.
  /// @throws std::runtime_error with the exception's text if the expression throws.
  Json evaluate(const std::string& expression) {
    Json p = object({{"expression", Json(expression)},
                     {"awaitPromise", Json(true)},
                     {"returnByValue", Json(true)}});
    Json r = call("Runtime.evaluate", p);
    if (r.contains("exceptionDetails"))
      throw std::runtime_error("Chromium: " + expression +
                               " threw: " + r.at("exceptionDetails").dump());
    const Json& result = r.at("result");
    return result.contains("value") ? result.at("value") : Json();
  }

  /// A key press (keyDown, then keyUp) as a user's keyboard sends it: @p key as in
  /// KeyboardEvent.key, @p code its physical key, @p keyCode the Windows virtual key code.
  void press(const std::string& key, const std::string& code, int keyCode,
             const std::string& text = "") {
    for (const char* type : {"keyDown", "keyUp"}) {
      Json e = object({{"type", Json(type)},
                       {"key", Json(key)},
                       {"code", Json(code)},
                       {"windowsVirtualKeyCode", Json(keyCode)}});
      if (!text.empty() && std::string(type) == "keyDown") e["text"] = text;
      call("Input.dispatchKeyEvent", e);
    }
  }

  /// A screenshot of the viewport: PNG bytes.
  std::vector<unsigned char> screenshot() {
    const Json r = call("Page.captureScreenshot", object({{"format", Json("png")}}));
    return base64(r.at("data").string());
  }

  /// Every event the browser sent so far (messages without an id), in order.
  const std::vector<Json>& events() const { return events_; }
  /// What the browser wrote to its standard output and error so far.
  std::string log() const {
    std::ifstream f(profile_ + "/chromium.log");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
  }

 private:
  Json send(const std::string& method, const Json& params, const std::string& session) {
    Json m = Json::object();
    const int id = ++lastId_;
    m["id"] = id;
    m["method"] = method;
    m["params"] = params;
    if (!session.empty()) m["sessionId"] = session;
    std::string text = m.dump();
    text.push_back('\0');
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(write_, text.data() + done, text.size() - done);
      if (n <= 0) throw std::runtime_error("Chromium: the browser is gone (" + method + ")");
      done += static_cast<std::size_t>(n);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs_);
    for (;;) {
      for (std::size_t k = 0; k < replies_.size(); ++k) {
        if (replies_[k].at("id").number() != id) continue;
        Json reply = replies_[k];
        replies_.erase(replies_.begin() + static_cast<long>(k));
        if (reply.contains("error"))
          throw std::runtime_error("Chromium: " + method + " failed: " + reply.at("error").dump());
        return reply.contains("result") ? reply.at("result") : Json::object();
      }
      if (std::chrono::steady_clock::now() > end)
        throw std::runtime_error("Chromium: no answer to " + method + " in time");
      pump(50);
    }
  }

  // Reads what has arrived (waiting up to @p waitMs for something) and sorts it into
  // replies and events.
  void pump(int waitMs) {
    pollfd p{read_, POLLIN, 0};
    if (::poll(&p, 1, waitMs) <= 0) return;
    char buf[1 << 16];
    const ssize_t n = ::read(read_, buf, sizeof buf);
    if (n <= 0) throw std::runtime_error("Chromium: the browser closed its pipe\n" + log());
    buffer_.append(buf, static_cast<std::size_t>(n));
    for (std::size_t end; (end = buffer_.find('\0')) != std::string::npos;) {
      Json m = Json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      if (m.contains("id")) {
        replies_.push_back(std::move(m));
      } else {
        if (m.at("method").string() == "Page.loadEventFired") loaded_ = true;
        events_.push_back(std::move(m));
      }
    }
  }

  bool waitForExit(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  static std::vector<unsigned char> base64(const std::string& s) {
    std::vector<unsigned char> out;
    unsigned value = 0;
    int bits = 0;
    for (char c : s) {
      int d = -1;
      if (c >= 'A' && c <= 'Z') d = c - 'A';
      if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
      if (c >= '0' && c <= '9') d = c - '0' + 52;
      if (c == '+') d = 62;
      if (c == '/') d = 63;
      if (d < 0) continue;  // padding
      value = (value << 6) | static_cast<unsigned>(d);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<unsigned char>((value >> bits) & 0xFF));
      }
    }
    return out;
  }

  pid_t pid_ = -1;
  int write_ = -1, read_ = -1;
  int lastId_ = 0;
  int timeoutMs_ = 20000;
  bool loaded_ = false;
  std::string profile_, session_, buffer_;
  std::vector<Json> replies_, events_;
};

}  // namespace replay_browser
