#pragma once
// `crownsph spectrum RUN_DIR [--time T] [--set KEY=VALUE ...] [--nev N] [--out FILE]`.
namespace crownsph {
int cmd_spectrum(int argc, char** argv);
}
