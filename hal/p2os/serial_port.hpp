// Non-blocking termios serial port for the Pioneer link: raw 8N1, no flow control, a fixed
// transmit queue whose partial writes resume where they stopped, and device-loss detection
// (EIO / ENXIO / hangup / vanished path) with reopen under exponential backoff.
#pragma once
#include <termios.h>
#include <cstddef>
#include <cstdint>

#include "hal/clock.hpp"

namespace hal::p2os {

enum class PortStatus : std::uint8_t {
    ok,          // did something (or nothing to do)
    would_block, // nothing available / kernel buffer full (EAGAIN)
    closed,      // not open (waiting for the backoff to retry)
    lost,        // the device went away just now; the port is closed and will be retried
};
const char* port_status_name(PortStatus s);

struct PortCounters {
    std::uint64_t bytes_read = 0, bytes_written = 0;
    std::uint64_t partial_writes = 0;   // write() took fewer bytes than offered
    std::uint64_t would_block = 0;      // EAGAIN on write
    std::uint64_t tx_overflow = 0;      // queue() refused: not enough room
    std::uint64_t opens = 0, open_failures = 0, losses = 0;
};

// Returns true for the bauds the Pioneer firmware uses: 9600 19200 38400 57600 115200.
bool supported_baud(int baud);
// The termios speed constant for a supported baud rate, B0 for any other.
speed_t termios_speed(int baud);

class SerialPort {
public:
    static constexpr std::size_t kTxCapacity = 512;

    struct Backoff {
        Micros first_us = 50'000;
        Micros max_us = 400'000;
    };

    SerialPort() = default;
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    // Remembers path and baud and tries to open now. false: see last_error(); service() retries.
    bool open(const char* path, int baud, Micros now_us);
    void set_backoff(Backoff b) { backoff_ = b; }
    // Changes the line speed of the open port (and for later reopens).
    bool set_baud(int baud);
    int baud() const { return baud_; }
    bool is_open() const { return fd_ >= 0; }
    int fd() const { return fd_; }

    // Reopens a lost / failed port once its backoff deadline has passed. Returns true when the
    // port is open after the call.
    bool service(Micros now_us);

    // Reads up to cap bytes into buf; n = bytes read.
    PortStatus read(std::uint8_t* buf, std::size_t cap, std::size_t& n, Micros now_us);
    // Appends a whole packet to the transmit queue, or nothing (false, counted) if it does not
    // fit. Nothing is written until flush().
    bool queue(const std::uint8_t* bytes, std::size_t n);
    // Writes queued bytes; a partial write leaves the rest queued for the next flush().
    PortStatus flush(Micros now_us);
    std::size_t tx_pending() const { return tx_len_ - tx_off_; }
    void drop_tx() { tx_len_ = tx_off_ = 0; }
    // Discards unread input in the kernel buffer.
    void drop_input();
    void close();

    const char* last_error() const { return err_; }
    const PortCounters& counters() const { return counters_; }

private:
    bool try_open(Micros now_us);
    void mark_lost(const char* what, int err, Micros now_us);

    int fd_ = -1;
    char path_[256] = {};
    int baud_ = 9600;
    Backoff backoff_;
    Micros retry_at_us_ = 0;
    Micros delay_us_ = 0;
    std::uint8_t tx_[kTxCapacity] = {};
    std::size_t tx_len_ = 0, tx_off_ = 0;
    char err_[320] = {};
    PortCounters counters_;
};

}  // namespace hal::p2os
