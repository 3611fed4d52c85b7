#pragma once
// The network race's two run modes (README "LAN race"): --serve runs the authoritative session in
// real time and sends it out, --join drives one car of it and draws what the server sends.
#include "crumple/app/options.hpp"

namespace crumple::app {

// Waits for --clients players, runs the scenario at 120 Hz in real time for --frames frames (or
// until every player has left), tells the players it is over, writes the report. Exit status 0; 2
// for a bad model or an address it cannot listen on; 1 when the players did not come within --wait.
int runServer(const Options& options);

// Connects (retrying for 10 s), sends its inputs, draws the snapshots interpolated and the damage
// the server sends. Exit status 0 when the server ends the session (or after --frames of its own,
// when it leaves); 2 when no server welcomed it; 1 when the server stopped answering.
int runClient(const Options& options);

}  // namespace crumple::app
