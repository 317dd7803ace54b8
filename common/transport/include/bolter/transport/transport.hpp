// The whole public API of bolter::transport.
#pragma once

#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/error.hpp>
#include <bolter/transport/participant.hpp>
#include <bolter/transport/qos.hpp>
#include <bolter/transport/shutdown.hpp>
#include <bolter/transport/status.hpp>
#include <bolter/transport/vendor.hpp>
