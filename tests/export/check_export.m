function check_export(file, omegas)
% CHECK_EXPORT  Octave side of tests/export/test_octave.py: load an aeroblade export with
% examples/flightmodel/load_aeroblade.m and print what an Octave user would compute from it, one
% quantity per line ("name v1 v2 ..."), for the Python test to compare with the solver.
%   SPDX-License-Identifier: GPL-2.0-or-later
  ab = load_aeroblade(file);
  n = size(ab.M, 1);
  printf('n %d\n', n);
  printf('size_A %d %d\n', size(ab.A));
  printf('size_B %d %d\n', size(ab.B));
  printf('size_C %d %d\n', size(ab.C_out));
  printf('size_shape_w %d %d\n', size(ab.shape_w));
  sym = @(X) norm(X - X', 1) / max(norm(X, 1), realmin);
  printf('asym_M %.17g\n', sym(ab.M));
  printf('asym_Ke %.17g\n', sym(ab.Ke));
  printf('asym_Komega %.17g\n', sym(ab.Komega));
  printf('asym_K %.17g\n', sym(ab.K(ab.meta.omega_ref)));
  % eig(ss_A) at the reference condition: oscillatory roots sorted by modulus
  s = eig(ab.A);
  s = s(imag(s) > 0);
  [~, k] = sort(abs(s));
  s = s(k);
  printf('wn_hz'); printf(' %.17g', abs(s) / (2 * pi)); printf('\n');
  printf('wd_hz'); printf(' %.17g', imag(s) / (2 * pi)); printf('\n');
  printf('zeta'); printf(' %.17g', -real(s) ./ abs(s)); printf('\n');
  % the same from the rebuilt first-order matrix at omega_ref (must equal ss_A)
  printf('Asys_diff %.17g\n', norm(ab.Asys(ab.meta.omega_ref) - ab.A, 1) / norm(ab.A, 1));
  % K(Omega) at other rotor speeds: undamped frequencies of the reduced model
  for i = 1:numel(omegas)
    f = sqrt(sort(eig(ab.K(omegas(i)), ab.M))) / (2 * pi);
    printf('K_hz_%d', i); printf(' %.17g', f); printf('\n');
  end
  printf('outputs'); printf(' %s', ab.outputs{:}); printf('\n');
  if isempty(ab.sys)
    printf('sys none\n');
  else
    % the ss object: its poles are eig(A)
    p = pole(ab.sys);
    printf('sys %s %.17g\n', class(ab.sys), norm(sort(abs(p)) - sort(abs(eig(ab.A)))) / norm(abs(eig(ab.A))));
  end
  printf('octave done\n');
end
