/* Opening files without blocking on FIFOs (file_open.h). */
#include "file_open.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* fd as a stream in blocking mode; closes fd and NULL on failure. */
static FILE *stream_of(int fd, const char *mode, int *err)
{
    int fl = fcntl(fd, F_GETFL);
    FILE *fp = NULL;
    if (fl != -1 && fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != -1) {
        fp = fdopen(fd, mode);
    }
    if (fp == NULL) {
        *err = errno != 0 ? errno : EIO;
        close(fd);
    }
    return fp;
}

/* fd if fstat says its mode passes, else closes it: -1 and *err. */
static int keep_if(int fd, bool char_device_ok, int *err)
{
    struct stat st;
    if (fstat(fd, &st) != 0) {
        *err = errno != 0 ? errno : EIO;
    } else if (S_ISREG(st.st_mode) || (char_device_ok && S_ISCHR(st.st_mode))) {
        return fd;
    } else {
        *err = HOST_OPEN_NOT_REGULAR;
    }
    close(fd);
    return -1;
}

FILE *host_open_read(const char *path, int *err)
{
    errno = 0;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        *err = errno != 0 ? errno : EIO;
        return NULL;
    }
    fd = keep_if(fd, false, err);
    return fd < 0 ? NULL : stream_of(fd, "rb", err);
}

/* The open of host_open_write: an fd, or -1 and *err. */
static int open_write(const char *path, int *err)
{
    errno = 0;
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0666);
    if (fd < 0) {
        /* ENXIO: a FIFO without a reader (or a socket); EISDIR: a directory */
        *err = errno == ENXIO || errno == EISDIR ? HOST_OPEN_NOT_REGULAR
               : errno != 0                        ? errno
                                                   : EIO;
        return -1;
    }
    return keep_if(fd, true, err);
}

FILE *host_open_write(const char *path, int *err)
{
    int fd = open_write(path, err);
    return fd < 0 ? NULL : stream_of(fd, "wb", err);
}

bool host_check_write(const char *path, int *err)
{
    int fd = open_write(path, err);
    if (fd < 0) {
        return false;
    }
    close(fd);
    return true;
}

const char *host_open_error(int err)
{
    return err == HOST_OPEN_NOT_REGULAR ? "not a regular file" : strerror(err);
}
