// test_wm: the smallest window manager the viewer's --resize-test needs under Xvfb, which has
// none. Without one, glfwIconifyWindow is a request nobody acts on and the viewer's
// minimise path never runs. Usage: test_wm -- COMMAND ARGS...: takes over window management
// on $DISPLAY, runs COMMAND, handles its requests until it exits, returns its exit code.
// It maps windows (MapRequest), passes geometry requests through (ConfigureRequest), and
// iconifies on the ICCCM WM_CHANGE_STATE message (unmap + WM_STATE Iconic), which is what
// glfwIconifyWindow sends; glfwRestoreWindow then maps again (WM_STATE Normal).
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace {

constexpr long kNormalState = 1, kIconicState = 3;  // ICCCM 4.1.3.1

void setState(Display* d, Window w, long state) {
  const Atom wmState = XInternAtom(d, "WM_STATE", False);
  long data[2] = {state, None};
  XChangeProperty(d, w, wmState, wmState, 32, PropModeReplace,
                  reinterpret_cast<unsigned char*>(data), 2);
}

}  // namespace

int main(int argc, char** argv) {
  int first = 1;
  if (first < argc && std::strcmp(argv[first], "--") == 0) ++first;
  if (first >= argc) {
    std::fprintf(stderr, "usage: test_wm -- COMMAND [ARGS...]\n");
    return 2;
  }
  Display* d = XOpenDisplay(nullptr);
  if (!d) {
    std::fprintf(stderr, "test_wm: cannot open display\n");
    return 2;
  }
  const Window root = DefaultRootWindow(d);
  XSelectInput(d, root, SubstructureRedirectMask | SubstructureNotifyMask);
  XSync(d, False);  // redirection is in place before the command opens a window
  const Atom changeState = XInternAtom(d, "WM_CHANGE_STATE", False);

  const pid_t child = fork();
  if (child == 0) {
    close(ConnectionNumber(d));
    execvp(argv[first], argv + first);
    std::perror("test_wm: exec");
    _exit(127);
  }
  int status = 0;
  for (;;) {
    while (XPending(d)) {
      XEvent e;
      XNextEvent(d, &e);
      if (e.type == MapRequest) {
        XMapWindow(d, e.xmaprequest.window);
        setState(d, e.xmaprequest.window, kNormalState);
      } else if (e.type == ConfigureRequest) {
        const XConfigureRequestEvent& r = e.xconfigurerequest;
        XWindowChanges c{r.x, r.y, r.width, r.height, r.border_width, r.above, r.detail};
        XConfigureWindow(d, r.window, static_cast<unsigned>(r.value_mask), &c);
      } else if (e.type == ClientMessage && e.xclient.message_type == changeState &&
                 e.xclient.data.l[0] == kIconicState) {
        std::printf("test_wm: iconify\n");
        std::fflush(stdout);
        XUnmapWindow(d, e.xclient.window);
        setState(d, e.xclient.window, kIconicState);
      }
    }
    XFlush(d);
    if (waitpid(child, &status, WNOHANG) == child) break;
    usleep(2000);
  }
  XCloseDisplay(d);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
