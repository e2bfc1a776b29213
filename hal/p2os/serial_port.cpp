// termios serial port (see serial_port.hpp).
#include "hal/p2os/serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hal::p2os {

const char* port_status_name(PortStatus s) {
    switch (s) {
        case PortStatus::ok: return "ok";
        case PortStatus::would_block: return "would_block";
        case PortStatus::closed: return "closed";
        case PortStatus::lost: return "lost";
    }
    return "?";
}

speed_t termios_speed(int baud) {
    switch (baud) {
        case 9600: return B9600;
        case 19200: return B19200;
        case 38400: return B38400;
        case 57600: return B57600;
        case 115200: return B115200;
    }
    return B0;
}

bool supported_baud(int baud) { return termios_speed(baud) != B0; }

SerialPort::~SerialPort() { close(); }

bool SerialPort::open(const char* path, int baud, Micros now_us) {
    close();
    std::snprintf(path_, sizeof path_, "%s", path);
    if (!supported_baud(baud)) {
        std::snprintf(err_, sizeof err_, "%s: unsupported baud %d (9600 19200 38400 57600 115200)",
                      path_, baud);
        return false;
    }
    baud_ = baud;
    delay_us_ = 0;
    retry_at_us_ = now_us;
    return try_open(now_us);
}

bool SerialPort::try_open(Micros now_us) {
    const int fd = ::open(path_, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    const char* step = "open";
    termios tio{};
    if (fd < 0) goto fail;
    step = "tcgetattr";
    if (tcgetattr(fd, &tio) != 0) goto fail;
    cfmakeraw(&tio);
    tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
    tio.c_cflag |= CS8 | CLOCAL | CREAD;
    tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    // VMIN 1 so that an empty non-blocking read is EAGAIN and a read of 0 means hangup.
    tio.c_cc[VMIN] = 1;
    tio.c_cc[VTIME] = 0;
    cfsetispeed(&tio, termios_speed(baud_));
    cfsetospeed(&tio, termios_speed(baud_));
    step = "tcsetattr";
    if (tcsetattr(fd, TCSANOW, &tio) != 0) goto fail;
    tcflush(fd, TCIOFLUSH);
    fd_ = fd;
    ++counters_.opens;
    delay_us_ = 0;
    err_[0] = 0;
    return true;
fail:
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ++counters_.open_failures;
    std::snprintf(err_, sizeof err_, "%s: %s: %s", path_, step, std::strerror(err));
    delay_us_ = delay_us_ == 0 ? backoff_.first_us
                               : (delay_us_ * 2 > backoff_.max_us ? backoff_.max_us : delay_us_ * 2);
    retry_at_us_ = now_us + delay_us_;
    return false;
}

bool SerialPort::set_baud(int baud) {
    if (!supported_baud(baud)) return false;
    baud_ = baud;
    if (fd_ < 0) return true;
    termios tio{};
    if (tcgetattr(fd_, &tio) != 0) return false;
    cfsetispeed(&tio, termios_speed(baud));
    cfsetospeed(&tio, termios_speed(baud));
    return tcsetattr(fd_, TCSANOW, &tio) == 0;
}

bool SerialPort::service(Micros now_us) {
    if (fd_ >= 0) return true;
    if (path_[0] == 0 || now_us < retry_at_us_) return false;
    return try_open(now_us);
}

void SerialPort::mark_lost(const char* what, int err, Micros now_us) {
    std::snprintf(err_, sizeof err_, "%s: %s: %s", path_, what,
                  err ? std::strerror(err) : "hangup (end of file)");
    ::close(fd_);
    fd_ = -1;
    drop_tx();
    ++counters_.losses;
    delay_us_ = backoff_.first_us;
    retry_at_us_ = now_us + delay_us_;
}

PortStatus SerialPort::read(std::uint8_t* buf, std::size_t cap, std::size_t& n, Micros now_us) {
    n = 0;
    if (fd_ < 0) return PortStatus::closed;
    for (;;) {
        const ssize_t r = ::read(fd_, buf, cap);
        if (r > 0) {
            n = static_cast<std::size_t>(r);
            counters_.bytes_read += n;
            return PortStatus::ok;
        }
        if (r == 0) {
            mark_lost("read", 0, now_us);
            return PortStatus::lost;
        }
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return PortStatus::would_block;
        // EIO / ENXIO / ENODEV (adapter unplugged, pty master closed) and anything else
        // unexpected: close, report, and let service() reopen with backoff.
        mark_lost("read", errno, now_us);
        return PortStatus::lost;
    }
}

bool SerialPort::queue(const std::uint8_t* bytes, std::size_t n) {
    if (tx_off_ > 0 && tx_len_ + n > kTxCapacity) {
        std::memmove(tx_, tx_ + tx_off_, tx_len_ - tx_off_);
        tx_len_ -= tx_off_;
        tx_off_ = 0;
    }
    if (tx_len_ + n > kTxCapacity) {
        ++counters_.tx_overflow;
        return false;
    }
    std::memcpy(tx_ + tx_len_, bytes, n);
    tx_len_ += n;
    return true;
}

PortStatus SerialPort::flush(Micros now_us) {
    if (fd_ < 0) return PortStatus::closed;
    while (tx_off_ < tx_len_) {
        const ssize_t w = ::write(fd_, tx_ + tx_off_, tx_len_ - tx_off_);
        if (w > 0) {
            if (static_cast<std::size_t>(w) < tx_len_ - tx_off_) ++counters_.partial_writes;
            tx_off_ += static_cast<std::size_t>(w);  // resume after what was taken
            counters_.bytes_written += static_cast<std::size_t>(w);
            continue;
        }
        if (w < 0 && errno == EINTR) continue;
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            ++counters_.would_block;
            return PortStatus::would_block;
        }
        mark_lost("write", w < 0 ? errno : 0, now_us);
        return PortStatus::lost;
    }
    tx_len_ = tx_off_ = 0;
    return PortStatus::ok;
}

void SerialPort::drop_input() {
    if (fd_ >= 0) tcflush(fd_, TCIFLUSH);
}

void SerialPort::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    drop_tx();
}

}  // namespace hal::p2os
