function ab = load_aeroblade(file)
% LOAD_AEROBLADE  Load an aeroblade reduced-blade export (MAT v5, docs/export-format.md).
%   ab = load_aeroblade('ghm.mat') returns a struct with
%     ab.meta            metadata (units, frames, omega_ref, H, ...)
%     ab.M, ab.Ke, ab.Komega, ab.G, ab.C    modal matrices (n x n)
%     ab.A, ab.B, ab.C_out, ab.D            first-order model at omega_ref, x = [q; q'], u = modal forces
%     ab.sys             ss(A, B, C, D) when the Control System Toolbox / Octave control package is present
%     ab.lti             the aeroelastic linear model (export --linear, or a `linearize -o FILE.mat` file): a named
%                        ss (states, inputs u v w p q r theta_0 theta_1c theta_1s, outputs X Y Z L M N Q beta_0
%                        beta_1c beta_1s) when ss() is present, else a struct with A, B, C, D and the names;
%                        ab.lti_info the operating point (rotor speed, mu, controls, averaged)
%     ab.K(Omega)        stiffness K = H Ke + Omega^2 Komega at rotor speed Omega (rad/s)
%     ab.Asys(Omega)     the first-order A matrix at rotor speed Omega (Coriolis G scaled with Omega)
%   SI units, angles in degrees (modal torsion values in rad).
%   SPDX-License-Identifier: GPL-2.0-or-later
  d = load(file);
  ab = d;
  have_ss = exist('ss') == 2 || exist('ss') == 5;
  if exist('OCTAVE_VERSION', 'builtin') && ~have_ss
    try
      pkg load control   % Octave: ss() lives in the control package (Debian: octave-control)
      have_ss = exist('ss') == 2 || exist('ss') == 5;
    catch
    end
  end
  % the aeroelastic linear model: lti_* items of an export, or the items of a linearize file
  p = '';
  if isfield(d, 'lti_A'), p = 'lti_'; end
  if isfield(d, [p 'A']) && isfield(d, [p 'state_names'])
    L.A = d.([p 'A']); L.B = d.([p 'B']); L.C = d.([p 'C']); L.D = d.([p 'D']);
    L.state_names = d.([p 'state_names']); L.input_names = d.([p 'input_names']);
    L.output_names = d.([p 'output_names']); L.y0 = d.([p 'y0']);
    ab.lti = L;
    ab.lti_info = d.([p 'info']);
    if have_ss
      try
        ab.lti = ss(L.A, L.B, L.C, L.D, 'StateName', L.state_names, 'InputName', L.input_names, ...
                    'OutputName', L.output_names);
      catch
        ab.lti = L;
      end
    end
    if ~isfield(d, 'M'), return; end   % a linearize file: the linear model only
  end
  H = d.meta.H;
  n = size(d.M, 1);
  ab.A = d.ss_A; ab.B = d.ss_B; ab.C_out = d.ss_C; ab.D = d.ss_D;
  ab.K = @(Omega) H * d.Ke + Omega.^2 * d.Komega;
  Minv = inv(d.M);
  ab.Asys = @(Omega) [zeros(n), eye(n); -Minv * (H * d.Ke + Omega.^2 * d.Komega), -Minv * (d.C + Omega * d.G)];
  ab.outputs = d.ss_outputs;
  ab.sys = [];
  if have_ss
    try
      ab.sys = ss(d.ss_A, d.ss_B, d.ss_C, d.ss_D);
    catch
      ab.sys = [];   % Octave without the control package
    end
  end
end
