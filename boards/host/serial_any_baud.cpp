// termios2 with BOTHER: any bit rate. Kept apart from <termios.h>, whose
// struct termios clashes with the kernel's in <asm/termbits.h>.
#include <asm/ioctls.h>
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cstdint>

namespace ugv::boards::host {

bool set_any_baud(int fd, uint32_t baud) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
  t.c_cflag |= BOTHER;
  t.c_ispeed = baud;
  t.c_ospeed = baud;
  if (ioctl(fd, TCSETS2, &t) != 0) return false;
  struct termios2 check {};
  return ioctl(fd, TCGETS2, &check) == 0 && check.c_ospeed == baud;
}

}  // namespace ugv::boards::host
