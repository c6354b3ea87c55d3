function ab = load_aeroblade(file)
% LOAD_AEROBLADE  Load an aeroblade reduced-blade export (MAT v5, docs/export-format.md).
%   ab = load_aeroblade('ghm.mat') returns a struct with
%     ab.meta            metadata (units, frames, omega_ref, H, ...)
%     ab.M, ab.Ke, ab.Komega, ab.G, ab.C    modal matrices (n x n)
%     ab.A, ab.B, ab.C_out, ab.D            first-order model at omega_ref, x = [q; q'], u = modal forces
%     ab.sys             ss(A, B, C, D) when the Control System Toolbox / Octave control package is present
%     ab.K(Omega)        stiffness K = H Ke + Omega^2 Komega at rotor speed Omega (rad/s)
%     ab.Asys(Omega)     the first-order A matrix at rotor speed Omega (Coriolis G scaled with Omega)
%   SI units, angles in degrees (modal torsion values in rad).
%   SPDX-License-Identifier: GPL-2.0-or-later
  d = load(file);
  ab = d;
  H = d.meta.H;
  n = size(d.M, 1);
  ab.A = d.ss_A; ab.B = d.ss_B; ab.C_out = d.ss_C; ab.D = d.ss_D;
  ab.K = @(Omega) H * d.Ke + Omega.^2 * d.Komega;
  Minv = inv(d.M);
  ab.Asys = @(Omega) [zeros(n), eye(n); -Minv * (H * d.Ke + Omega.^2 * d.Komega), -Minv * (d.C + Omega * d.G)];
  ab.outputs = d.ss_outputs;
  ab.sys = [];
  if exist('OCTAVE_VERSION', 'builtin') && ~(exist('ss') == 2 || exist('ss') == 5)
    try
      pkg load control   % Octave: ss() lives in the control package (Debian: octave-control)
    catch
    end
  end
  if exist('ss') == 2 || exist('ss') == 5
    try
      ab.sys = ss(d.ss_A, d.ss_B, d.ss_C, d.ss_D);
    catch
      ab.sys = [];   % Octave without the control package
    end
  end
end
