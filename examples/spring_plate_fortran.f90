! spring_plate_fortran: an external structural code in Fortran coupled to
! the sphfsi fluid through the module sphfsi (sphfsi.f90, over the C API).
!
! The same plate on a spring as spring_plate_cpp.cpp (read that one for the
! model): a rigid plate, 0.1 m x 0.06 m, 3 kg per metre of depth, on a
! vertical spring of 2000 N/m, stepped exactly for a load held constant
! over each step; the tank of water around it is sphfsi's.
!
!   spring_plate_fortran CASE.toml OUT.csv [FRAMES_DIR]
!
! OUT.csv: t, y, v, Fy every 5 ms, byte for byte what the C and C++
! examples write for the same run.
program spring_plate_fortran
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t
  use sphfsi
  implicit none
  real(c_double), parameter :: mass = 500.0d0 * 0.1d0 * 0.06d0   ! [kg/m]
  real(c_double), parameter :: stiffness = 2000.0d0               ! [N/m per m]
  real(c_double), parameter :: gravity = 9.81d0                   ! [m/s^2]
  real(c_double), parameter :: sample_every = 0.005d0             ! [s]
  type(fsi_participant) :: fluid
  character(len=512) :: case_file, out_file, frames
  ! The interface mesh: coords(d, k) of node k, facets(:, j) the node ids
  ! of segment j; ids 1..4 are Fortran's own numbering.
  real(c_double) :: coords(2, 4) = reshape([0.15d0, 0.06d0, 0.25d0, 0.06d0, &
                                            0.25d0, 0.12d0, 0.15d0, 0.12d0], [2, 4])
  integer(c_int64_t) :: facets(2, 4) = reshape([1, 2, 2, 3, 3, 4, 4, 1], [2, 4])
  integer(c_int64_t) :: ids(4) = [1, 2, 3, 4]
  real(c_double) :: forces(2, 4), displacement(2, 4), velocity(2, 4)
  real(c_double) :: y, v, t, dt, next_sample, fy
  integer :: status, particles, unit

  if (command_argument_count() < 2) then
    print '(a)', 'usage: spring_plate_fortran CASE.toml OUT.csv [FRAMES_DIR]'
    stop 1
  end if
  call get_command_argument(1, case_file)
  call get_command_argument(2, out_file)

  ! 1. The fluid of the case file; frames if a folder is given.
  if (command_argument_count() > 2) then
    call get_command_argument(3, frames)
    call fsi_create(trim(case_file), fluid, status, name="plate", output=trim(frames))
  else
    call fsi_create(trim(case_file), fluid, status, name="plate")
  end if
  call check(status, 'create')

  ! 2. The interface mesh and the fluid around it.
  call fsi_set_interface_mesh(fluid, coords, facets, status, ids)
  call check(status, 'mesh')
  call fsi_initialize(fluid, status)
  call check(status, 'initialize')
  call fsi_interface_particles(fluid, particles, status)
  print '(a,i0,a)', 'plate: ', particles, ' interface particles'

  ! 3. The time loop: forces in, structure step, state out, fluid step.
  y = 0.0d0; v = 0.0d0; next_sample = 0.0d0
  displacement = 0.0d0; velocity = 0.0d0
  open (newunit=unit, file=trim(out_file), status='replace', action='write')
  do while (fsi_is_coupling_ongoing(fluid))
    call fsi_fluid_time_step_size(fluid, dt, status)
    call check(status, 'dt')
    call fsi_read_forces(fluid, forces, status)
    call check(status, 'read forces')
    fy = resultant(forces)
    call fsi_time(fluid, t, status)
    if (t >= next_sample) then
      call write_row(unit, t, y, v, fy)
      do while (next_sample <= t)
        next_sample = next_sample + sample_every
      end do
    end if
    call step_spring(y, v, fy, dt)
    displacement(2, :) = y   ! the plate moves rigidly: every node by y
    velocity(2, :) = v
    call fsi_write_displacements(fluid, displacement, status)
    call check(status, 'write displacements')
    call fsi_write_velocities(fluid, velocity, status)
    call check(status, 'write velocities')
    call fsi_advance(fluid, dt, status)
    call check(status, 'advance')
  end do
  call fsi_read_forces(fluid, forces, status)
  fy = resultant(forces)
  call fsi_time(fluid, t, status)
  call write_row(unit, t, y, v, fy)
  close (unit)
  print '(a,es12.6,a,es12.6,a)', 'plate: t = ', t, ' s, heave ', y, ' m'
  call fsi_finalize(fluid, status)
  call fsi_destroy(fluid)

contains

  ! The plate's vertical resultant, summed over the nodes in order.
  real(c_double) function resultant(f)
    real(c_double), intent(in) :: f(:, :)
    integer :: k
    resultant = 0.0d0
    do k = 1, size(f, 2)
      resultant = resultant + f(2, k)
    end do
  end function

  ! One step of m y'' = F - k y - m g with F constant (exact).
  subroutine step_spring(y, v, force, dt)
    real(c_double), intent(inout) :: y, v
    real(c_double), intent(in) :: force, dt
    real(c_double) :: w, yeq, c, s, d
    w = sqrt(stiffness / mass)
    yeq = (force - mass * gravity) / stiffness
    c = cos(w * dt)
    s = sin(w * dt)
    d = y - yeq
    y = yeq + d * c + (v / w) * s
    v = v * c - d * w * s
  end subroutine

  ! A row as C's "%23.16E" writes it.
  subroutine write_row(unit, t, y, v, fy)
    integer, intent(in) :: unit
    real(c_double), intent(in) :: t, y, v, fy
    write (unit, '(es23.16e2,",",es23.16e2,",",es23.16e2,",",es23.16e2)') t, y, v, fy
  end subroutine

  ! Stops with the message and the status as exit code on an error.
  subroutine check(status, what)
    integer, intent(in) :: status
    character(len=*), intent(in) :: what
    if (status /= FSI_OK) then
      print '(a,a,a,a,a,i0,a)', 'spring_plate_fortran: ', what, ': ', fsi_last_error(), &
        ' (code ', status, ')'
      error stop 2
    end if
  end subroutine

end program
