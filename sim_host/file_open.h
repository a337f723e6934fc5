/* Opening the files amr_sim reads and writes, only when they cannot block:
 * open(2) of a FIFO waits for its other end (forever, when nobody opens
 * it), and a read from a terminal or a socket waits for input. Every path
 * amr_sim opens by name goes through these (maps, images, MovingAI maps
 * and scenarios, scenario files, --queries; --log, --csv, --md, --paths).
 * Nothing here allocates beyond the FILE. */
#ifndef AMR_HOST_FILE_OPEN_H
#define AMR_HOST_FILE_OPEN_H

#include <stdbool.h>
#include <stdio.h>

/* The error of a path that exists but is not a file we open (an errno
 * value is positive). */
#define HOST_OPEN_NOT_REGULAR (-1)

/* Opens path for reading (binary) when it is a regular file: opened with
 * O_NONBLOCK, so that a FIFO does not block the open, then fstat()ed,
 * anything but S_ISREG (FIFO, directory, device, socket) refused, and
 * O_NONBLOCK cleared again. NULL on failure, with *err an errno value or
 * HOST_OPEN_NOT_REGULAR. */
FILE *host_open_read(const char *path, int *err);

/* Opens path for writing (created, or truncated) when it is a regular
 * file or a character device: /dev/null and a terminal are fine outputs.
 * A FIFO, socket, directory or block device is refused without blocking
 * (O_NONBLOCK: a FIFO without a reader fails with ENXIO, reported as
 * HOST_OPEN_NOT_REGULAR as well; one with a reader is closed again).
 * So /dev/stdout works on a terminal but not into a pipe: leave the
 * option out for stdout. NULL on failure, *err as for host_open_read. */
FILE *host_open_write(const char *path, int *err);

/* host_open_write's check for a library that opens path itself (liblcm's
 * event log): path is opened as host_open_write does (so created or
 * truncated) and closed again. */
bool host_check_write(const char *path, int *err);

/* "not a regular file" for HOST_OPEN_NOT_REGULAR, else strerror(err). */
const char *host_open_error(int err);

#endif
